#include "experiments/runner/slurm_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "experiments/runner/child_process.h"
#include "experiments/runner/config.h"
#include "experiments/runner/grid.h"
#include "experiments/runner/result_store.h"
#include "experiments/runner/run_command.h"
#include "experiments/runner/slurm_script.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;

// The path of the running program, so that the tasks run this very build.
std::string OwnProgram() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? std::string() : self.string();
}

// The sweep's follow-up command lines name the same binary, file and options.
std::string SlurmCommandLine(const SlurmArgs& args, const SlurmJobOptions& options) {
  std::string line = ShellQuote(options.binary) + " slurm " + ShellQuote(options.experiment_file) +
                     " --out " + ShellQuote(options.out_dir) + " --shards " +
                     std::to_string(options.shards);
  if (args.parallel > 0) line += " --parallel " + std::to_string(args.parallel);
  if (!args.partition.empty()) line += " --partition " + ShellQuote(args.partition);
  if (!args.time.empty()) line += " --time " + ShellQuote(args.time);
  if (args.cpus_per_task > 0) line += " --cpus-per-task " + std::to_string(args.cpus_per_task);
  for (const std::string& arg : args.sbatch_args) line += " " + ShellQuote("--sbatch-arg=" + arg);
  if (args.retry_failed) line += " --retry-failed";
  return line;
}

// The job id sbatch --parsable prints: "123" or "123;cluster".
std::optional<std::string> ParsableJobId(const std::string& printed) {
  std::string id = printed.substr(0, printed.find_first_of(";\n"));
  while (!id.empty() && (id.back() == '\r' || id.back() == ' ')) id.pop_back();
  if (id.empty() || id.size() > 20) return std::nullopt;
  for (const char c : id) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  return id;
}

// What one sbatch call gave: the job id, or the message to show.
struct Submission {
  std::optional<std::string> job_id;
  std::string error;
};

Submission Submit(const std::string& sbatch, const std::vector<std::string>& args) {
  Submission submission;
  std::string command = "sbatch";
  for (const std::string& arg : args) command += " " + ShellQuote(arg);
  ProgramResult result;
  try {
    result = RunProgram(sbatch, args);
  } catch (const std::system_error& e) {
    submission.error = "`" + command + "` could not start: " + e.what();
    return submission;
  }
  if (result.exit_code != 0) {
    std::string stderr_text = result.err.empty() ? result.out : result.err;
    while (!stderr_text.empty() && stderr_text.back() == '\n') stderr_text.pop_back();
    submission.error = "`" + command + "` failed with exit status " +
                       std::to_string(result.exit_code) +
                       (stderr_text.empty() ? " and printed nothing" : ":\n" + stderr_text);
    return submission;
  }
  submission.job_id = ParsableJobId(result.out);
  if (!submission.job_id) {
    submission.error = "`" + command + "` printed '" + result.out.substr(0, 200) +
                       "', expected a job id (sbatch --parsable prints ID or ID;CLUSTER)";
  }
  return submission;
}

// The job options from the command line; throws base::InputError for bad ones.
SlurmJobOptions JobOptions(const SlurmArgs& args, const ExperimentConfig& config, size_t runs) {
  SlurmJobOptions options;
  if (args.shards < 1 || args.shards > static_cast<int>(runs)) {
    throw base::InputError("--shards: expected 1 to " + std::to_string(runs) + ", the runs of " +
                           config.name + " (a shard without runs would do nothing), got " +
                           std::to_string(args.shards));
  }
  if (args.binary.empty() || !fs::path(args.binary).is_absolute()) {
    throw base::InputError("the ltldmp program's own path: expected an absolute path, got '" +
                           args.binary + "'");
  }
  options.binary = args.binary;
  options.experiment_file = fs::absolute(args.experiment_file).lexically_normal().string();
  fs::path out_dir = fs::absolute(args.out_dir.empty() ? "results/" + config.name : args.out_dir)
                         .lexically_normal();
  if (!out_dir.has_filename()) out_dir = out_dir.parent_path();  // no trailing '/'
  options.out_dir = out_dir.string();
  options.name = config.name;
  options.shards = args.shards;
  options.parallel = args.parallel;
  options.partition = args.partition;
  options.time = args.time;
  options.cpus_per_task = args.cpus_per_task;
  options.sbatch_args = args.sbatch_args;
  options.retry_failed = args.retry_failed;
  CheckSlurmJobOptions(options);
  return options;
}

// The runs of the sweep that already have a record in the results folder.
struct Recorded {
  int done = 0;
  int failed = 0;
};

// Counts the records and writes the two scripts and the log folder. Reading the records also
// refuses a folder that holds another experiment's runs now, before any job is queued, instead
// of in every task. Throws on a bad folder.
Recorded PrepareFolder(const SlurmJobOptions& options, const std::vector<RunSpec>& runs,
                       const std::string& array_script, const std::string& merge_script) {
  Recorded recorded;
  const ResultStore store(options.out_dir);
  for (const RunSpec& run : runs) {
    const std::optional<RunRecord> record = store.Read(run);
    if (record) ++(record->status == RunStatus::kOk ? recorded.done : recorded.failed);
  }
  fs::create_directories(SlurmLogFolder(options));  // sbatch does not create log folders
  base::WriteFileAtomically(array_script, ArrayScript(options));
  base::WriteFileAtomically(merge_script, MergeScript(options));
  return recorded;
}

// What was written and, when some runs have a record, what the tasks will still run.
void PrintWritten(const SlurmJobOptions& options, const std::string& array_script,
                  const std::string& merge_script, int total, const Recorded& recorded,
                  std::ostream& out) {
  const int done = recorded.done, failed = recorded.failed;
  out << "wrote " << array_script << " (" << options.shards << " shards of the " << total
      << " runs of " << options.name;
  if (options.parallel > 0) out << ", at most " << options.parallel << " at a time";
  out << ") and " << merge_script << "\n";
  const int to_run = total - done - (options.retry_failed ? 0 : failed);
  if (done + failed > 0) {
    out << "resuming: " << done + failed << " of " << total << " runs have a record in "
        << options.out_dir;
    if (failed > 0) {
      out << " (" << failed << " failed"
          << (options.retry_failed ? ", rerun because of --retry-failed"
                                   : "; --retry-failed reruns them")
          << ")";
    }
    if (to_run > 0) {
      out << "; the tasks run only the other " << to_run << "\n";
    } else {
      out << "; the tasks find nothing to run, the merge rebuilds results.csv and table.md\n";
    }
  }
}

// The job ids and how to watch, inspect and resume the sweep.
void PrintSubmitted(const SlurmArgs& args, const SlurmJobOptions& options,
                    const std::string& array_id, const std::string& merge_id, std::ostream& out) {
  const std::string logs = SlurmLogFolder(options);
  out << "array job " << array_id << ": shards 1-" << options.shards << ", logs " << logs
      << "/array-" << array_id << "_<shard>.out\n"
      << "merge job " << merge_id << ": runs when every shard succeeded (cancelled when one "
      << "fails or is cancelled), log " << logs << "/merge-" << merge_id << ".out\n"
      << "watch:    squeue -j " << array_id << "," << merge_id << "\n"
      << "          sacct -X -j " << array_id << "," << merge_id
      << " -o JobID,JobName,State,ExitCode,Elapsed   (where accounting is enabled)\n"
      << "          " << ShellQuote(options.binary) << " run "
      << ShellQuote(options.experiment_file) << " --out " << ShellQuote(options.out_dir)
      << " --list   (each run: done, failed, pending)\n"
      << "results:  " << options.out_dir << "/results.csv and table.md, written by the merge\n"
      << "resume:   " << SlurmCommandLine(args, options) << "\n"
      << "          (after the jobs ended, when a shard failed or was cancelled: reruns only the "
         "runs without a record)\n";
}

// Submits the array, then the merge that depends on it.
int SubmitJobs(const std::string& sbatch, const SlurmArgs& args, const SlurmJobOptions& options,
               const std::string& array_script, const std::string& merge_script, std::ostream& out,
               std::ostream& err) {
  const Submission array = Submit(sbatch, {"--parsable", array_script});
  if (!array.job_id) {
    err << "error: submitting the array: " << array.error << "\n";
    return kExitInputError;
  }
  const std::string& array_id = *array.job_id;
  const Submission merge = Submit(sbatch, {"--parsable", "--dependency=afterok:" + array_id,
                                           "--kill-on-invalid-dep=yes", merge_script});
  if (!merge.job_id) {
    err << "error: the array is submitted as job " << array_id
        << " but submitting the merge failed: " << merge.error
        << "\nSubmit the merge when the cause is fixed (`sbatch --dependency=afterok:" << array_id
        << " --kill-on-invalid-dep=yes " << ShellQuote(merge_script)
        << "`), or cancel the array (`scancel " << array_id << "`)\n";
    return kExitInputError;
  }
  PrintSubmitted(args, options, array_id, *merge.job_id, out);
  return kExitSuccess;
}

}  // namespace

int SubmitSlurmSweep(const SlurmArgs& args, const std::vector<ExperimentKind>& kinds,
                     std::ostream& out, std::ostream& err) {
  ExperimentConfig config;
  try {
    config = LoadExperimentConfig(args.experiment_file, kinds);
  } catch (const std::exception& e) {
    return ReportError(err, e);
  }
  const std::vector<RunSpec> runs = ExpandGrid(config);

  SlurmJobOptions options;
  try {
    options = JobOptions(args, config, runs.size());
  } catch (const base::InputError& e) {
    return ReportError(err, e, kExitUsageError);
  }

  std::string sbatch;
  if (!args.dry_run) {
    const std::optional<std::string> found = FindProgram("sbatch", args.path);
    if (!found) {
      err << "error: sbatch was not found on PATH (" << args.path
          << "); run `ltldmp slurm` where Slurm's commands are installed (a login node), or "
             "add --dry-run to only write the scripts\n";
      return kExitInputError;
    }
    sbatch = *found;
  }

  const std::string array_script = SlurmFolder(options) + "/array.sbatch";
  const std::string merge_script = SlurmFolder(options) + "/merge.sbatch";
  Recorded recorded;
  try {
    recorded = PrepareFolder(options, runs, array_script, merge_script);
  } catch (const std::exception& e) {
    return ReportError(err, e);
  }
  PrintWritten(options, array_script, merge_script, static_cast<int>(runs.size()), recorded, out);
  if (args.dry_run) {
    out << "dry run, nothing submitted; to submit:\n"
        << "  sbatch --parsable " << ShellQuote(array_script) << "\n"
        << "  sbatch --parsable --dependency=afterok:<array job id> --kill-on-invalid-dep=yes "
        << ShellQuote(merge_script) << "\n";
    return kExitSuccess;
  }
  return SubmitJobs(sbatch, args, options, array_script, merge_script, out, err);
}

namespace {

// The command line of `slurm` into `args`.
void AddSlurmOptions(CLI::App* slurm, SlurmArgs* args) {
  slurm->add_option("experiment", args->experiment_file, "The experiment file (YAML), as for run.")
      ->required()
      ->type_name("FILE.yaml");
  slurm
      ->add_option("--out,-o", args->out_dir,
                   "Results folder, on a file system every node sees at the same path; the "
                   "scripts and logs go to DIR/slurm/.")
      ->type_name("DIR")
      ->default_str("results/<name>");
  slurm
      ->add_option(
          "--shards", args->shards,
          "Array tasks, each running every N-th run of the grid (at most the grid's runs).")
      ->required()
      ->type_name("N")
      ->check(CheckPositiveInteger, "");
  slurm->add_option("--parallel", args->parallel, "At most M tasks at a time (--array=1-N%M).")
      ->type_name("M")
      ->check(CheckPositiveInteger, "");
  slurm->add_option("--partition", args->partition, "Partition of both jobs.")->type_name("P");
  slurm
      ->add_option("--time", args->time,
                   "Time limit of each task and of the merge: minutes, HH:MM:SS, D-HH, ...")
      ->type_name("T");
  slurm
      ->add_option("--cpus-per-task", args->cpus_per_task,
                   "Cores of each array task; `ltldmp run` in the task then runs that many runs "
                   "at a time.")
      ->type_name("C")
      ->check(CheckPositiveInteger, "");
  slurm
      ->add_option("--sbatch-arg", args->sbatch_args,
                   "One more sbatch option for both jobs (repeatable), written with '=': "
                   "--sbatch-arg=--mem=4G --sbatch-arg=--account=proj.")
      ->type_name("ARG")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  slurm->add_flag("--retry-failed", args->retry_failed,
                  "The tasks also rerun runs recorded as failed.");
  slurm->add_flag("--dry-run", args->dry_run,
                  "Only write the scripts and print the sbatch commands; submit nothing.");
}

const char kSlurmFooter[] =
    "What it does: writes DIR/slurm/array.sbatch (task K runs `ltldmp run FILE --out DIR "
    "--shard auto`, i.e. shard K of N, with this program's and the file's absolute paths) and "
    "DIR/slurm/merge.sbatch (`ltldmp run FILE --out DIR --merge-only`), then submits\n"
    "  sbatch --parsable DIR/slurm/array.sbatch\n"
    "  sbatch --parsable --dependency=afterok:<array> --kill-on-invalid-dep=yes "
    "DIR/slurm/merge.sbatch\n"
    "and prints both job ids and the commands to watch them. A task exits 3 when a run of its "
    "shard failed, so the merge is then cancelled instead of building an incomplete table.\n"
    "\n"
    "Needs: the same path to this program, the file and DIR on every node (a shared file "
    "system with atomic rename in one folder, e.g. NFS, Lustre, GPFS).\n"
    "\n"
    "Resume: after a shard failed, was cancelled or timed out, run the same command again; "
    "runs that have a record are skipped, so only the missing ones run and no row is "
    "duplicated.\n"
    "\n"
    "Exit status: 0 submitted (or written, with --dry-run); 1 bad experiment file or results "
    "folder, sbatch not found, or sbatch failed (its message is shown); 2 bad command line.";

}  // namespace

void AddSlurmCommand(CLI::App& app, CommandRunner* runner,
                     const std::vector<ExperimentKind>* kinds) {
  auto args = std::make_shared<SlurmArgs>();
  CLI::App* slurm = app.add_subcommand(
      "slurm",
      "Run an experiment file on a Slurm cluster: a job array of N shards (`ltldmp run "
      "--shard auto`) into one shared results folder, then a merge job. Resubmitting resumes.");
  AddSlurmOptions(slurm, args.get());
  slurm->footer(kSlurmFooter);
  slurm->callback([args, runner, kinds] {
    *runner = [args, kinds](std::ostream& out, std::ostream& err) {
      SlurmArgs resolved = *args;
      resolved.binary = OwnProgram();
      const char* path = std::getenv("PATH");
      resolved.path = path == nullptr ? "" : path;
      return SubmitSlurmSweep(resolved, *kinds, out, err);
    };
  });
}

}  // namespace ltldmp::experiments::runner
