#include "experiments/runner/run_command.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "experiments/runner/config.h"
#include "experiments/runner/default_jobs.h"
#include "experiments/runner/grid.h"
#include "experiments/runner/result_store.h"
#include "experiments/runner/sweep.h"

namespace ltldmp::experiments::runner {
namespace {

int TerminalWidth() {
  winsize size{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 0;
}

bool ParsePositive(const std::string& text, int* value) {
  if (text.empty() || text.size() > 9) return false;
  int parsed = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
    parsed = parsed * 10 + (c - '0');
  }
  *value = parsed;
  return parsed >= 1;
}

// `--list`: one line per run of the shard with its state in the folder.
void ListRuns(const ExperimentConfig& config, const Shard& shard, const std::string& out_dir,
              std::ostream& out) {
  const std::vector<RunSpec> runs = ExpandGrid(config);
  const ResultStore store(out_dir);
  int done = 0, failed = 0, pending = 0;
  for (const RunSpec& run : runs) {
    if (run.index % shard.count != shard.index - 1) continue;
    const std::optional<RunRecord> record = store.Read(run);
    const char* state = "pending";
    if (!record) {
      ++pending;
    } else if (record->status == RunStatus::kOk) {
      state = "done";
      ++done;
    } else {
      state = "failed";
      ++failed;
    }
    char index[16];
    std::snprintf(index, sizeof(index), "%5d", run.index);
    out << index << "  " << state << std::string(8 - std::string(state).size(), ' ') << run.id
        << "\n";
  }
  out << done + failed + pending << " runs";
  if (shard.count > 1) out << " in shard " << shard.index << "/" << shard.count;
  out << " of " << runs.size() << ": " << done << " done, " << failed << " failed, " << pending
      << " pending (in " << out_dir << ")\n";
}

}  // namespace

std::string CheckPositiveInteger(const std::string& text) {
  int value = 0;
  if (ParsePositive(text, &value)) return {};
  return "expected an integer >= 1, got '" + text + "'";
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !ParsePositive(text.substr(0, slash), &shard.index) ||
      !ParsePositive(text.substr(slash + 1), &shard.count) || shard.index > shard.count) {
    throw base::InputError("--shard: expected K/N with 1 <= K <= N, e.g. 2/8, got '" + text + "'");
  }
  return shard;
}

Shard ShardFromSlurm(const std::function<const char*(const char*)>& environment) {
  const auto read = [&](const char* name, bool required, long long fallback) {
    const char* value = environment(name);
    if (value == nullptr) {
      if (!required) return fallback;
      throw base::InputError(
          std::string("--shard auto: expected Slurm's array variables SLURM_ARRAY_TASK_ID, "
                      "SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT (set in a task of "
                      "`sbatch --array`), got no ") +
          name);
    }
    const std::string text = value;
    long long parsed = 0;
    bool ok = !text.empty() && text.size() <= 12;
    for (const char c : text) ok = ok && c >= '0' && c <= '9';
    if (ok) parsed = std::stoll(text);
    if (!ok) {
      throw base::InputError(std::string("--shard auto: expected ") + name +
                             " to be an integer >= 0, got '" + text.substr(0, 40) + "'");
    }
    return parsed;
  };
  const long long id = read("SLURM_ARRAY_TASK_ID", true, 0);
  const long long min = read("SLURM_ARRAY_TASK_MIN", true, 0);
  const long long count = read("SLURM_ARRAY_TASK_COUNT", true, 0);
  const long long step = read("SLURM_ARRAY_TASK_STEP", false, 1);
  const std::string values = "SLURM_ARRAY_TASK_ID=" + std::to_string(id) +
                             ", SLURM_ARRAY_TASK_MIN=" + std::to_string(min) +
                             ", SLURM_ARRAY_TASK_STEP=" + std::to_string(step) +
                             ", SLURM_ARRAY_TASK_COUNT=" + std::to_string(count);
  if (count < 1 || step < 1 || id < min || (id - min) % step != 0 ||
      (id - min) / step + 1 > count || count > 1000000) {
    throw base::InputError(
        "--shard auto: expected an array task id in an evenly spaced range (e.g. --array=1-8 "
        "or 0-15:1), got " +
        values);
  }
  Shard shard;
  shard.index = static_cast<int>((id - min) / step + 1);
  shard.count = static_cast<int>(count);
  return shard;
}

int RunExperiment(const RunArgs& args, const std::vector<ExperimentKind>& kinds, std::ostream& out,
                  std::ostream& err, const ProgressReporter::Options& progress) {
  Shard shard;
  try {
    if (args.shard == "auto") {
      shard = ShardFromSlurm([](const char* name) { return std::getenv(name); });
    } else if (!args.shard.empty()) {
      shard = ParseShard(args.shard);
    }
    if (args.jobs < 1) {
      throw base::InputError("--jobs: expected an integer >= 1, got " + std::to_string(args.jobs));
    }
  } catch (const base::InputError& e) {
    return ReportError(err, e, kExitUsageError);
  }
  try {
    const ExperimentConfig config = LoadExperimentConfig(args.experiment_file, kinds);
    const std::string out_dir = args.out_dir.empty() ? "results/" + config.name : args.out_dir;
    if (args.list) {
      ListRuns(config, shard, out_dir, out);
      return kExitSuccess;
    }
    SweepOptions options;
    options.out_dir = out_dir;
    options.jobs = args.jobs;
    options.shard_index = shard.index;
    options.shard_count = shard.count;
    options.retry_failed = args.retry_failed;
    options.merge_only = args.merge_only;
    options.progress = progress;
    options.stop = args.stop;
    const SweepSummary summary = RunSweep(config, options, out, err);
    return summary.Complete(args.merge_only) ? kExitSuccess : kExitRunsFailed;
  } catch (const std::exception& e) {
    return ReportError(err, e);
  }
}

std::string DescribeKinds(const std::vector<ExperimentKind>& kinds) {
  if (kinds.empty()) return "Experiment kinds: none are registered in this build.\n";
  std::string text = "Experiment kinds ('kind: NAME' in the file) and their settings:\n";
  for (const ExperimentKind& kind : kinds) {
    text += "\n  " + kind.name + (kind.help.empty() ? "" : ": " + kind.help) + "\n";
    for (const SettingSpec& spec : kind.settings) {
      char head[128];
      std::snprintf(head, sizeof(head), "    %-22s %-7s default %-10s ", spec.name.c_str(),
                    SettingTypeName(spec.type), spec.default_value.c_str());
      text += head + spec.help;
      if (!spec.choices.empty()) {
        text += " (one of";
        for (size_t i = 0; i < spec.choices.size(); ++i) {
          text += (i == 0 ? " " : ", ") + spec.choices[i];
        }
        text += ")";
      }
      text += "\n";
    }
    if (!kind.metrics.empty()) {
      text += "    metrics:";
      for (const std::string& metric : kind.metrics) text += " " + metric;
      text += "\n";
    }
  }
  return text;
}

namespace {

// The command line of `run` into `args`; args->jobs is the default of --jobs.
void AddRunOptions(CLI::App* run, RunArgs* args) {
  run->add_option("experiment", args->experiment_file,
                  "The experiment file (YAML): kind, settings, grid, table; format below.")
      ->required()
      ->type_name("FILE.yaml");
  run->add_option("--out,-o", args->out_dir,
                  "Results folder; created. Rerunning with the same folder resumes.")
      ->type_name("DIR")
      ->default_str("results/<name>");
  run->add_option("--jobs,-j", args->jobs,
                  "Runs in parallel, each on one thread; default: the cores this process may use; "
                  "inside a Slurm job its allocation (SLURM_CPUS_PER_TASK, else "
                  "SLURM_JOB_CPUS_PER_NODE).")
      ->type_name("N")
      ->default_str(std::to_string(args->jobs))
      ->check(CheckPositiveInteger, "");
  CLI::Option* shard =
      run->add_option("--shard", args->shard,
                      "Run only the runs with grid index % N == K-1 (K from 1), so N cluster jobs "
                      "split the sweep; merge their folders with --merge-only. 'auto': K and N "
                      "from Slurm's array variables (SLURM_ARRAY_TASK_ID, _MIN, _STEP, _COUNT).")
          ->type_name("K/N|auto")
          ->check(
              [](const std::string& text) -> std::string {
                if (text == "auto") return {};
                try {
                  ParseShard(text);
                  return {};
                } catch (const base::InputError& e) {
                  return std::string(e.what()).substr(std::string("--shard: ").size());
                }
              },
              "");
  CLI::Option* retry = run->add_flag("--retry-failed", args->retry_failed,
                                     "Also recompute runs recorded as failed (by default a "
                                     "failed run counts as done: failures are results).");
  CLI::Option* merge =
      run->add_flag("--merge-only", args->merge_only,
                    "Run nothing: merge DIR/runs/*.csv (e.g. shard folders copied together) into "
                    "DIR/results.csv and DIR/table.md.");
  // --jobs is harmless with --merge-only and --list (an edited command line keeps it), but a
  // shard or a retry would be silently ignored, so those are refused.
  merge->excludes(shard)->excludes(retry);
  run->add_flag("--list", args->list,
                "Run nothing: print each run's index, state (done, failed, pending) and id.")
      ->excludes(merge)
      ->excludes(retry);
}

// The help's footer: the experiment file, the results folder, Slurm and the exit status, then
// the kinds this build can run.
std::string RunFooter(const std::vector<ExperimentKind>& kinds) {
  return "The experiment file:\n"
         "  name: avoid_sweep          # names the default results folder results/<name>\n"
         "  description: Table 1, avoid rows\n"
         "  kind: two_d                # one of the kinds below\n"
         "  settings: {epochs: 200}    # fixed values; settings not given take their defaults\n"
         "  grid:                      # runs = cartesian product, first key varies slowest\n"
         "    mode: [constrained, adversarial]\n"
         "    seed: {from: 1, count: 5}   # ints only: 1, 2, 3, 4, 5\n"
         "  table:                     # how table.md aggregates (optional)\n"
         "    group_by: [mode]         # default: the grid settings\n"
         "    columns: [test_constraint_soft]  # metrics, mean ± std over a group; default: all\n"
         "    reference:               # published numbers, printed beside ours\n"
         "      - {mode: constrained, test_constraint_soft: 0.0272}\n"
         "Unknown keys and settings, wrong types and empty grids are errors (file:line:col).\n"
         "\n"
         "The results folder: DIR/runs/<run>.csv (one row per finished run: run id, every "
         "setting, the metrics, seconds, status ok|failed, failure reason, and the commit, build "
         "flags and CPU model that made it), DIR/logs/<run>.csv "
         "(per-epoch log), DIR/files/<run>/ (extra files), DIR/results.csv (all rows in grid "
         "order), DIR/table.md (also printed), DIR/experiment.yaml (a copy of the file). A run is "
         "done when its DIR/runs file exists; files are written atomically, so after an "
         "interruption (even kill -9) the same command finishes the rest and loses or duplicates "
         "nothing.\n"
         "\n"
         "A Slurm job array of 8 shards into one shared folder, then the merge:\n"
         "  sbatch --array=1-8 --cpus-per-task=16 --wrap \\\n"
         "    'ltldmp run sweep.yaml --out results/sweep --jobs 16 --shard auto'\n"
         "  sbatch --dependency=afterok:<array job id> --kill-on-invalid-dep=yes --wrap \\\n"
         "    'ltldmp run sweep.yaml --out results/sweep --merge-only'\n"
         "\n"
         "Exit status: 0 done, every run of the shard ok (--merge-only: every run of the grid); "
         "1 bad experiment file or results folder; 2 bad command line; 3 everything was recorded "
         "but some runs failed (their reasons are in results.csv; --retry-failed reruns them) or, "
         "for --merge-only, some runs failed or have no result yet.\n"
         "\n" +
         DescribeKinds(kinds);
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandRunner* runner, const std::vector<ExperimentKind>* kinds) {
  auto args = std::make_shared<RunArgs>();
  args->jobs = DefaultJobs([](const char* name) { return std::getenv(name); }, UsableCores());
  CLI::App* run = app.add_subcommand(
      "run",
      "Run an experiment file, a sweep over settings and seeds, into a results folder: one CSV "
      "row per run, results.csv and a Markdown table. Parallel, resumable, shardable.");

  AddRunOptions(run, args.get());
  run->footer(RunFooter(*kinds));

  run->callback([args, runner, kinds] {
    *runner = [args, kinds](std::ostream& out, std::ostream& err) {
      ProgressReporter::Options progress;
      // Redrawing with '\r' only makes sense on a terminal; a log file gets one line per run.
      progress.terminal = &err == &std::cerr && isatty(STDERR_FILENO) == 1;
      progress.width = progress.terminal ? TerminalWidth() : 0;
      return RunExperiment(*args, *kinds, out, err, progress);
    };
  });
}

}  // namespace ltldmp::experiments::runner
