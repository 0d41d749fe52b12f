#include "experiments/runner/slurm_script.h"

#include <regex>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::experiments::runner {
namespace {

bool HasWhiteSpace(const std::string& text) {
  return text.find_first_of(" \t\r\n\v\f") != std::string::npos;
}

// A value for an #SBATCH line: sbatch splits the line at white space outside double quotes, so
// a value with spaces goes in double quotes (CheckSlurmJobOptions refuses the characters that
// would need escaping inside them).
std::string SbatchWord(const std::string& text) {
  return HasWhiteSpace(text) ? "\"" + text + "\"" : text;
}

// The lines both scripts share after the job name: partition, time, the user's options.
std::string CommonOptions(const SlurmJobOptions& options) {
  std::string lines;
  if (!options.partition.empty()) lines += "#SBATCH --partition=" + options.partition + "\n";
  if (!options.time.empty()) lines += "#SBATCH --time=" + options.time + "\n";
  for (const std::string& arg : options.sbatch_args) lines += "#SBATCH " + SbatchWord(arg) + "\n";
  return lines;
}

std::string RunCommand(const SlurmJobOptions& options) {
  return ShellQuote(options.binary) + " run " + ShellQuote(options.experiment_file) + " --out " +
         ShellQuote(options.out_dir);
}

void Expect(bool ok, const std::string& option, const std::string& expected,
            const std::string& got) {
  if (!ok) throw base::InputError(option + ": expected " + expected + ", got " + got);
}

}  // namespace

std::string ShellQuote(const std::string& text) {
  static const std::regex plain("[A-Za-z0-9_./=:,+@%^-]+");
  if (std::regex_match(text, plain)) return text;
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

void CheckSlurmTime(const std::string& text) {
  if (text == "UNLIMITED" || text == "INFINITE") return;
  static const std::regex days_form("[0-9]{1,5}-[0-9]{1,2}(:[0-9]{1,2}){0,2}");
  static const std::regex plain_form("[0-9]{1,7}(:[0-9]{1,2}){0,2}");
  bool ok = std::regex_match(text, days_form) || std::regex_match(text, plain_form);
  // Every field after a ':' is minutes or seconds; the field after a '-' is hours.
  for (size_t colon = text.find(':'); ok && colon != std::string::npos;
       colon = text.find(':', colon + 1)) {
    ok = std::stoi(text.substr(colon + 1)) < 60;
  }
  const size_t dash = text.find('-');
  if (ok && dash != std::string::npos) ok = std::stoi(text.substr(dash + 1)) < 24;
  Expect(ok, "--time",
         "a Slurm time limit: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED "
         "(e.g. 90, 2:00:00, 1-12)",
         "'" + text + "'");
}

void CheckSlurmJobOptions(const SlurmJobOptions& options) {
  Expect(options.shards >= 1, "--shards", "an integer >= 1", std::to_string(options.shards));
  Expect(options.parallel >= 0, "--parallel", "an integer >= 1", std::to_string(options.parallel));
  Expect(options.cpus_per_task >= 0, "--cpus-per-task", "an integer >= 1",
         std::to_string(options.cpus_per_task));
  Expect(options.out_dir.find_first_of("\n\"\\%") == std::string::npos, "--out",
         "a folder whose path has no newline, '\"', '\\' or '%' (sbatch and Slurm's log file "
         "names read them specially)",
         "'" + options.out_dir + "'");
  Expect(!HasWhiteSpace(options.partition), "--partition", "a partition name without spaces",
         "'" + options.partition + "'");
  if (!options.time.empty()) CheckSlurmTime(options.time);
  for (const std::string& arg : options.sbatch_args) {
    const bool is_option = arg.size() >= 2 && arg[0] == '-' && arg != "--";
    const bool one_line = arg.find_first_of("\r\n") == std::string::npos;
    const bool quotable = !HasWhiteSpace(arg) || arg.find_first_of("\"\\") == std::string::npos;
    Expect(is_option && one_line && quotable, "--sbatch-arg",
           "one sbatch option on one line, in its long form with '=' when it has a value "
           "(e.g. --sbatch-arg=--mem=4G --sbatch-arg=--account=proj); with spaces, no '\"' or "
           "'\\'",
           "'" + arg + "'");
  }
}

std::string SlurmFolder(const SlurmJobOptions& options) { return options.out_dir + "/slurm"; }

std::string SlurmLogFolder(const SlurmJobOptions& options) {
  return SlurmFolder(options) + "/logs";
}

std::string ArrayScript(const SlurmJobOptions& options) {
  std::string array = "1-" + std::to_string(options.shards);
  if (options.parallel > 0) array += "%" + std::to_string(options.parallel);
  std::string script =
      "#!/bin/bash\n"
      "# Written by `ltldmp slurm`: task K of this job array runs shard K of the sweep (`ltldmp "
      "run\n"
      "# --shard auto` reads K and N from Slurm's variables). The runs already recorded in the\n"
      "# results folder are skipped, so submitting the same script again only runs the others.\n"
      "#SBATCH --job-name=ltldmp-" +
      options.name + "\n#SBATCH --array=" + array +
      "\n#SBATCH --output=" + SbatchWord(SlurmLogFolder(options) + "/array-%A_%a.out") + "\n";
  if (options.cpus_per_task > 0) {
    script += "#SBATCH --cpus-per-task=" + std::to_string(options.cpus_per_task) + "\n";
  }
  script += CommonOptions(options);
  script +=
      "echo \"ltldmp slurm: array task $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT (job "
      "${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID) on $(hostname)\"\n"
      "exec " +
      RunCommand(options) + " --shard auto" + (options.retry_failed ? " --retry-failed" : "") +
      "\n";
  return script;
}

std::string MergeScript(const SlurmJobOptions& options) {
  return "#!/bin/bash\n"
         "# Written by `ltldmp slurm`: merges the shards' run records into results.csv and\n"
         "# table.md. Submitted with --dependency=afterok:<array job> --kill-on-invalid-dep=yes,\n"
         "# so it runs only when every shard succeeded and is cancelled when one did not.\n"
         "#SBATCH --job-name=ltldmp-" +
         options.name +
         "-merge\n#SBATCH --output=" + SbatchWord(SlurmLogFolder(options) + "/merge-%j.out") +
         "\n" + CommonOptions(options) + "exec " + RunCommand(options) + " --merge-only\n";
}

}  // namespace ltldmp::experiments::runner
