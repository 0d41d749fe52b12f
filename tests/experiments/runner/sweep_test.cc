#include "experiments/runner/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "base/build_info.h"
#include "base/input_error.h"
#include "experiments/runner/config.h"
#include "tests/experiments/runner/fake_kind.h"
#include "tests/experiments/runner/sync.h"
#include "tests/support/csv_fields.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;
using test::Barrier;
using test::Event;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;
using Table = std::vector<std::vector<std::string>>;

// 2 tasks x 2 modes x 3 seeds = 12 runs.
constexpr char kSweep[] = R"(name: fake_sweep
description: A sweep of the fake kind.
kind: fake
settings:
  epochs: 4
grid:
  task: [avoid, patrol]
  mode: [train, adversarial]
  seed: {from: 1, count: 3}
table:
  group_by: [task, mode]
  columns: [score]
  reference:
    - {task: avoid, mode: train, score: 0.0272}
)";

class SweepTest : public ::testing::Test {
 protected:
  ExperimentConfig Config(const std::string& yaml = kSweep) {
    return ParseExperimentConfig(yaml, "exp.yaml", kinds_);
  }
  fs::path Dir(const std::string& name) const { return scratch_.path() / name; }

  SweepSummary Sweep(const ExperimentConfig& config, const fs::path& dir, int jobs = 1,
                     int shard_index = 1, int shard_count = 1, bool retry_failed = false,
                     bool merge_only = false) {
    SweepOptions options;
    options.out_dir = dir;
    options.jobs = jobs;
    options.shard_index = shard_index;
    options.shard_count = shard_count;
    options.retry_failed = retry_failed;
    options.merge_only = merge_only;
    std::ostringstream out, err;
    const SweepSummary summary = RunSweep(config, options, out, err);
    out_ = out.str();
    err_ = err.str();
    return summary;
  }

  // results.csv without the seconds column, which is the one value that differs between two
  // otherwise identical sweeps.
  static Table Results(const fs::path& dir) {
    Table rows = ::ltldmp::test::CsvFields(test::ReadFile(dir / "results.csv"), "results.csv");
    if (rows.empty()) return rows;
    const auto seconds = std::find(rows[0].begin(), rows[0].end(), "seconds") - rows[0].begin();
    for (auto& row : rows) row.erase(row.begin() + seconds);
    return rows;
  }

  static std::vector<std::string> Ids(const Table& rows) {
    std::vector<std::string> ids;
    for (size_t r = 1; r < rows.size(); ++r) ids.push_back(rows[r][0]);
    return ids;
  }

  static std::vector<std::string> GridIds(const ExperimentConfig& config) {
    std::vector<std::string> ids;
    for (const RunSpec& run : ExpandGrid(config)) ids.push_back(run.id);
    return ids;
  }

  static size_t CountFiles(const fs::path& folder) {
    if (!fs::is_directory(folder)) return 0;
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
  }

  static std::set<std::string> FileNames(const fs::path& folder) {
    std::set<std::string> names;
    if (!fs::is_directory(folder)) return names;
    for (const auto& entry : fs::directory_iterator(folder)) {
      names.insert(entry.path().filename().string());
    }
    return names;
  }

  // The ids of the runs in the order the progress without a terminal printed them finished:
  // "[3/12] ok 0.0 s  ID" or "[3/12] failed 0.0 s  ID: reason".
  static std::vector<std::string> FinishOrder(const std::string& err) {
    std::vector<std::string> ids;
    std::istringstream lines(err);
    for (std::string line; std::getline(lines, line);) {
      const size_t id = line.find("  ");
      if (line.empty() || line[0] != '[' || id == std::string::npos) continue;
      const size_t end = line.find(": ", id);
      ids.push_back(line.substr(id + 2, end == std::string::npos ? end : end - id - 2));
    }
    return ids;
  }

  // Sweeps `config` into `dir` on 2 threads in a child process in which every run with grid
  // index >= `finished` blocks, and kills the child with SIGKILL once both threads block. Needs
  // at least finished + 2 runs, so that each thread reaches a blocking run.
  void KillWhenBlocked(const ExperimentConfig& config, const fs::path& dir, size_t finished) {
    int started[2], release[2];
    ASSERT_EQ(pipe(started), 0);
    ASSERT_EQ(pipe(release), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(started[0]);
      close(release[1]);
      probe_->on_run = [&](const RunContext& context) {
        if (context.index() < static_cast<int>(finished)) return;
        const char byte = 'b';
        if (write(started[1], &byte, 1) != 1) _exit(3);
        // The test never writes to `release`: this returns when the test's end closes it, or
        // when the guard runs out, and the child then leaves without finishing the run.
        pollfd wait = {release[0], POLLIN, 0};
        poll(&wait, 1, static_cast<int>(4 * test::kHangGuard.count()));
        _exit(4);
      };
      SweepOptions options;
      options.out_dir = dir;
      options.jobs = 2;
      std::ostringstream out, err;
      try {
        RunSweep(config, options, out, err);
      } catch (...) {
        _exit(2);
      }
      _exit(5);  // the sweep ended although its runs block
    }
    close(started[1]);
    close(release[0]);
    int blocked = 0;
    const auto deadline = std::chrono::steady_clock::now() + test::kHangGuard;
    while (blocked < 2) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      pollfd readable = {started[0], POLLIN, 0};
      const int ready = poll(&readable, 1, static_cast<int>(std::max<long>(left.count(), 0)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) break;  // the hang guard ran out
      char bytes[8];
      const ssize_t got = read(started[0], bytes, sizeof(bytes));
      if (got <= 0) break;  // the child ended
      blocked += static_cast<int>(got);
    }
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    close(started[0]);
    close(release[1]);
    ASSERT_EQ(blocked, 2) << "of the 2 threads, those that reached a blocking run within "
                          << test::kHangGuard.count() << " ms (child's wait status " << status
                          << ")";
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the child ended by itself before the kill, wait status " << status;
  }

  ::ltldmp::test::ScratchDir scratch_;
  std::shared_ptr<test::FakeProbe> probe_ = std::make_shared<test::FakeProbe>();
  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(probe_)};
  std::string out_, err_;
};

TEST_F(SweepTest, RunsEveryRunAndFillsTheResultsFolder) {
  const ExperimentConfig config = Config();
  const SweepSummary summary = Sweep(config, Dir("out"), 2);
  EXPECT_EQ(summary.grid_runs, 12);
  EXPECT_EQ(summary.ran, 12);
  EXPECT_EQ(summary.skipped, 0);
  EXPECT_EQ(summary.merged, 12);
  EXPECT_EQ(probe_->Calls().size(), 12u);
  EXPECT_EQ(CountFiles(Dir("out") / "runs"), 12u);
  EXPECT_EQ(CountFiles(Dir("out") / "logs"), 12u);
  EXPECT_EQ(test::ReadFile(Dir("out") / "experiment.yaml"), kSweep);
  EXPECT_EQ(test::ReadFile(Dir("out") / "logs" / "task=avoid,mode=train,seed=1.csv"),
            "epoch,loss\n1,1.000000\n2,0.500000\n3,0.333333\n4,0.250000\n");

  const Table rows = Results(Dir("out"));
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"run", "task", "mode", "seed", "epochs", "lr", "verbose",
                                      "throw_seed", "fail_seed", "score", "label", "epochs_run",
                                      "status", "failure", "commit", "build", "cpu"}));
  EXPECT_EQ(Ids(rows), GridIds(config)) << "results.csv is in grid order";
  EXPECT_EQ(rows[3], (std::vector<std::string>{
                         "task=avoid,mode=train,seed=3", "avoid", "train", "3", "4", "0.5", "false",
                         "-1", "-1", "5.5", "avoid/train", "4", "ok", "", base::ThisBuild().commit,
                         base::ThisBuild().flags, base::CpuModel()}));

  // The table is printed and written; score = seed * 0.5 + 4 over seeds 1..3 = 5 ± 0.5.
  const std::string table = test::ReadFile(Dir("out") / "table.md");
  EXPECT_EQ(out_, table);
  EXPECT_THAT(table, HasSubstr("| task | mode | n | failed | score | score (reference) |\n"));
  EXPECT_THAT(table, HasSubstr("| avoid | train | 3 | 0 | 5 ± 0.5 | 0.0272 |\n"));
  EXPECT_THAT(table, HasSubstr("| patrol | adversarial | 3 | 0 | 5 ± 0.5 |  |\n"));
  // Progress without a terminal: one line per run, then the timing summary.
  EXPECT_THAT(err_, HasSubstr("run fake_sweep: 12 runs; 0 done before, 12 to run on 2 threads"));
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 14);
  EXPECT_THAT(err_, HasSubstr("] ok "));
  EXPECT_THAT(err_, HasSubstr("[12/12] ok"));
  EXPECT_THAT(err_, HasSubstr("timing: 12 runs in "));
  EXPECT_THAT(err_, HasSubstr(" s summed over runs ("));
  EXPECT_THAT(err_, HasSubstr(" runs/s"));
}

TEST_F(SweepTest, StopStartsNoFurtherRunAndKeepsTheFinishedOnes) {
  const ExperimentConfig config = Config();
  std::atomic<bool> stop{false};
  std::atomic<int> started{0};
  probe_->on_run = [&](const RunContext&) {
    if (++started == 5) stop = true;  // as Ctrl-C during the fifth run
  };
  SweepOptions options;
  options.out_dir = Dir("out");
  options.jobs = 1;
  options.stop = &stop;
  std::ostringstream out, err;
  const SweepSummary summary = RunSweep(config, options, out, err);
  EXPECT_EQ(summary.ran, 5) << "the run in progress finishes and is recorded";
  EXPECT_EQ(summary.not_started, 7);
  EXPECT_EQ(summary.merged, 5);
  EXPECT_EQ(summary.missing, 7);
  EXPECT_EQ(CountFiles(Dir("out") / "runs"), 5u);
  EXPECT_FALSE(summary.Complete(false) && summary.missing == 0);
  // The rerun does only the rest.
  probe_->on_run = nullptr;
  probe_->calls.clear();
  const SweepSummary rest = Sweep(config, Dir("out"));
  EXPECT_EQ(rest.skipped, 5);
  EXPECT_EQ(rest.ran, 7);
}

TEST_F(SweepTest, ResumeRecomputesOnlyTheMissingRuns) {
  const ExperimentConfig config = Config();
  Sweep(config, Dir("out"));
  const std::vector<std::string> ids = GridIds(config);
  for (const int index : {0, 5, 11}) fs::remove(Dir("out") / "runs" / (ids[index] + ".csv"));
  probe_->calls.clear();

  const SweepSummary summary = Sweep(config, Dir("out"), 2);
  EXPECT_EQ(summary.skipped, 9);
  EXPECT_EQ(summary.ran, 3);
  EXPECT_THAT(probe_->Calls(), UnorderedElementsAre(ids[0], ids[5], ids[11]));
  const Table rows = Results(Dir("out"));
  EXPECT_EQ(Ids(rows), ids) << "each run exactly once, in grid order";

  // Nothing missing: a third run computes nothing.
  probe_->calls.clear();
  EXPECT_EQ(Sweep(config, Dir("out")).ran, 0);
  EXPECT_TRUE(probe_->Calls().empty());
  EXPECT_THAT(err_, HasSubstr("timing: nothing to run, 12 of 12 runs had results already"));
}

TEST_F(SweepTest, AKilledRunLeavesATemporaryFileThatTheRerunRemovesAndRecomputes) {
  const ExperimentConfig config = Config();
  Sweep(config, Dir("out"));
  const Table complete = Results(Dir("out"));
  const std::vector<std::string> ids = GridIds(config);
  // What kill -9 during run 4's write leaves: no result, half a temporary file (and a log).
  fs::remove(Dir("out") / "runs" / (ids[4] + ".csv"));
  scratch_.Write("out/runs/." + ids[4] + ".csv.tmp-node1-4242-7", "run,task,mo");
  scratch_.Write("out/logs/." + ids[4] + ".csv.tmp-node1-4242-6", "epoch,lo");
  fs::remove(Dir("out") / "results.csv");
  probe_->calls.clear();

  const SweepSummary summary = Sweep(config, Dir("out"));
  EXPECT_EQ(summary.removed_temporaries, 2);
  EXPECT_EQ(probe_->Calls(), std::vector<std::string>{ids[4]});
  EXPECT_THAT(err_, HasSubstr("(removed 2 partial files of interrupted runs)"));
  EXPECT_EQ(CountFiles(Dir("out") / "runs"), 12u);
  EXPECT_EQ(CountFiles(Dir("out") / "logs"), 12u);
  EXPECT_EQ(Results(Dir("out")), complete);
}

// Kill -9 of a sweep on 2 threads while it holds exactly `finished` finished runs: runs with
// grid index >= `finished` block inside the kind (on a pipe nobody writes) after telling the
// test through another pipe that they have started. Once the two threads have each said so,
// every run before them has been recorded (a thread takes its next run only after recording
// the last) and nothing else can happen, so the kill lands with exactly those runs recorded.
TEST_F(SweepTest, Kill9KeepsTheFinishedRunsAndTheRerunDoesOnlyTheRest) {
  const ExperimentConfig config =
      Config("name: k\nkind: fake\ngrid:\n  seed: {from: 1, count: 24}\n");
  const std::vector<RunSpec> runs = ExpandGrid(config);
  for (const size_t finished : {0u, 9u, 22u}) {
    SCOPED_TRACE(std::to_string(finished) + " runs finished before the kill");
    const fs::path dir = Dir("out" + std::to_string(finished));
    KillWhenBlocked(config, dir, finished);
    if (HasFatalFailure()) return;

    std::set<std::string> expected;
    std::vector<std::string> records;
    for (size_t i = 0; i < finished; ++i) {
      expected.insert(runs[i].name + ".csv");
      records.push_back(test::ReadFile(dir / "runs" / (runs[i].name + ".csv")));
    }
    EXPECT_EQ(FileNames(dir / "runs"), expected) << "the finished runs, and only they";
    EXPECT_EQ(FileNames(dir / "logs"), expected);
    EXPECT_FALSE(fs::exists(dir / "results.csv")) << "killed before the merge";

    probe_->calls.clear();
    const SweepSummary summary = Sweep(config, dir, 2);
    EXPECT_EQ(summary.skipped, static_cast<int>(finished));
    EXPECT_EQ(summary.ran, static_cast<int>(runs.size() - finished));
    EXPECT_EQ(summary.failed, 0);
    EXPECT_EQ(summary.removed_temporaries, 0);
    std::vector<std::string> rest;
    for (size_t i = finished; i < runs.size(); ++i) rest.push_back(runs[i].id);
    EXPECT_THAT(probe_->Calls(), ::testing::UnorderedElementsAreArray(rest))
        << "the rerun does exactly the runs that had not finished";
    EXPECT_EQ(Ids(Results(dir)), GridIds(config)) << "every run exactly once";
    EXPECT_EQ(CountFiles(dir / "runs"), runs.size()) << "no temporary file left";
    for (size_t i = 0; i < finished; ++i) {
      EXPECT_EQ(test::ReadFile(dir / "runs" / (runs[i].name + ".csv")), records[i])
          << runs[i].id << ": a record from before the kill stays as it was";
    }
  }
}

TEST_F(SweepTest, ShardsIntoOneFolderOrCopiedTogetherMergeToTheUnshardedResults) {
  const ExperimentConfig config = Config();
  Sweep(config, Dir("all"), 2);
  const Table unsharded = Results(Dir("all"));
  const std::vector<std::string> ids = GridIds(config);

  // Three shards into one shared folder, as a job array on a shared file system does.
  for (int k = 1; k <= 3; ++k) {
    probe_->calls.clear();
    const SweepSummary summary = Sweep(config, Dir("shared"), 1, k, 3);
    EXPECT_EQ(summary.shard_runs, 4);
    std::vector<std::string> expected;
    for (size_t i = 0; i < ids.size(); ++i) {
      if (static_cast<int>(i % 3) == k - 1) expected.push_back(ids[i]);
    }
    EXPECT_EQ(probe_->Calls(), expected) << "shard " << k;
  }
  EXPECT_EQ(Results(Dir("shared")), unsharded);

  // Three shards into separate folders, copied together, then --merge-only.
  for (int k = 1; k <= 3; ++k) Sweep(config, Dir("shard" + std::to_string(k)), 2, k, 3);
  const SweepSummary partial = Sweep(config, Dir("shard2"), 1, 1, 1, false, true);
  EXPECT_EQ(partial.merged, 4);
  EXPECT_EQ(partial.missing, 8);
  EXPECT_THAT(err_, HasSubstr("note: 8 of 12 runs have no result in"));
  fs::create_directories(Dir("merged"));
  for (int k = 1; k <= 3; ++k) {
    fs::copy(Dir("shard" + std::to_string(k)), Dir("merged"),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  probe_->calls.clear();
  const SweepSummary merged = Sweep(config, Dir("merged"), 1, 1, 1, false, true);
  EXPECT_TRUE(probe_->Calls().empty()) << "--merge-only runs nothing";
  EXPECT_EQ(merged.merged, 12);
  EXPECT_EQ(merged.missing, 0);
  EXPECT_EQ(Results(Dir("merged")), unsharded);
  EXPECT_EQ(test::ReadFile(Dir("merged") / "table.md"), test::ReadFile(Dir("all") / "table.md"));
}

TEST_F(SweepTest, FailedRunsAreRecordedWithStatusAndReasonAndRetriedOnlyWhenAsked) {
  const ExperimentConfig config = Config(
      "name: f\nkind: fake\nsettings:\n  throw_seed: 2\n  fail_seed: 3\ngrid:\n  seed: [1, 2, 3]\n"
      "table:\n  group_by: []\n  columns: [score]\n");
  const SweepSummary summary = Sweep(config, Dir("out"), 2);
  EXPECT_EQ(summary.ran, 3);
  EXPECT_EQ(summary.failed, 2);
  const Table rows = Results(Dir("out"));
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string>& header = rows[0];
  auto at = [&header](const std::vector<std::string>& row, const std::string& column) {
    return row[std::find(header.begin(), header.end(), column) - header.begin()];
  };
  EXPECT_EQ(at(rows[1], "status"), "ok");
  EXPECT_EQ(at(rows[2], "status"), "failed");
  EXPECT_EQ(at(rows[2], "failure"), "exception: fake exception for seed 2");
  EXPECT_EQ(at(rows[2], "score"), "") << "an exception leaves no metrics";
  EXPECT_EQ(at(rows[3], "status"), "failed");
  EXPECT_EQ(at(rows[3], "failure"), "fake divergence, loss nan at epoch 2");
  EXPECT_EQ(at(rows[3], "score"), "4.5") << "a returned failure keeps its metrics";
  EXPECT_THAT(err_, HasSubstr("failed 0.0 s  seed=2: exception: fake exception for seed 2\n"));
  EXPECT_THAT(err_, HasSubstr("; 2 failed\n"));
  EXPECT_THAT(out_, HasSubstr("| n | failed | score |\n|---:|---:|---:|\n| 1 | 2 | 3.5 |\n"));

  probe_->calls.clear();
  EXPECT_EQ(Sweep(config, Dir("out")).ran, 0) << "failures are results: not retried";
  EXPECT_TRUE(probe_->Calls().empty());
  EXPECT_THAT(err_, HasSubstr("(--retry-failed recomputes failed ones)"));
  const SweepSummary retried = Sweep(config, Dir("out"), 1, 1, 1, true);
  EXPECT_EQ(retried.ran, 2);
  EXPECT_EQ(probe_->Calls(), (std::vector<std::string>{"seed=2", "seed=3"}));
  EXPECT_EQ(Ids(Results(Dir("out"))), (std::vector<std::string>{"seed=1", "seed=2", "seed=3"}));
}

TEST_F(SweepTest, ResultsAreTheSameForOneAndTwoJobs) {
  const ExperimentConfig config = Config(
      "name: d\nkind: fake\ngrid:\n  lr: [0.25, 1, 0.5]\n  seed: {from: 0, count: 4}\n"
      "settings:\n  fail_seed: 2\n");
  const std::vector<RunSpec> runs = ExpandGrid(config);
  Sweep(config, Dir("one"), 1);
  // On two threads run 0 waits until the last run has started, which the other thread reaches
  // only after finishing every run between: the runs finish out of grid order.
  Event last_started;
  probe_->on_run = [&](const RunContext& context) {
    if (context.index() == static_cast<int>(runs.size()) - 1) last_started.Set();
    if (context.index() == 0) {
      EXPECT_TRUE(last_started.WaitFor()) << "the last run did not start while run 0 ran";
    }
  };
  Sweep(config, Dir("two"), 2);
  const std::vector<std::string> order = FinishOrder(err_);
  ASSERT_EQ(order.size(), runs.size()) << err_;
  EXPECT_GE(std::find(order.begin(), order.end(), runs[0].id) - order.begin(),
            static_cast<std::ptrdiff_t>(runs.size()) - 2)
      << "run 0 finished among the last two";

  EXPECT_EQ(Results(Dir("one")), Results(Dir("two")));
  EXPECT_EQ(test::ReadFile(Dir("one") / "table.md"), test::ReadFile(Dir("two") / "table.md"));
  for (const RunSpec& run : runs) {
    EXPECT_EQ(test::ReadFile(Dir("one") / "logs" / (run.name + ".csv")),
              test::ReadFile(Dir("two") / "logs" / (run.name + ".csv")));
  }
}

// Runs meet at a barrier in rounds of 3, which they can pass only when 3 run at the same time;
// the probe's count of runs inside shows that more never do.
TEST_F(SweepTest, JobsRunInParallelUpToTheLimit) {
  const ExperimentConfig config =
      Config("name: p\nkind: fake\ngrid:\n  seed: {from: 1, count: 6}\n");
  Barrier barrier(3);
  probe_->on_run = [&](const RunContext& context) {
    EXPECT_TRUE(barrier.ArriveAndWait())
        << context.id() << ": fewer than 3 runs ran at the same time";
  };
  const SweepSummary summary = Sweep(config, Dir("out"), 3);
  EXPECT_EQ(summary.ran, 6);
  EXPECT_EQ(summary.failed, 0);
  EXPECT_EQ(probe_->max_running.load(), 3);
}

// More jobs than runs: one thread per run, all at once.
TEST_F(SweepTest, MoreJobsThanRunsRunThemAllAtOnce) {
  const ExperimentConfig config = Config("name: p\nkind: fake\ngrid:\n  seed: [1, 2]\n");
  Barrier barrier(2);
  probe_->on_run = [&](const RunContext& context) {
    EXPECT_TRUE(barrier.ArriveAndWait()) << context.id() << ": the 2 runs did not run together";
  };
  EXPECT_EQ(Sweep(config, Dir("out"), 8).ran, 2);
  EXPECT_THAT(err_, HasSubstr("2 to run on 2 threads"));
}

// One job: every run on the calling thread, each alone, in grid order.
TEST_F(SweepTest, OneJobRunsOneRunAtATimeInGridOrder) {
  const ExperimentConfig config =
      Config("name: p\nkind: fake\ngrid:\n  seed: {from: 1, count: 6}\n");
  const std::thread::id caller = std::this_thread::get_id();
  probe_->on_run = [&](const RunContext& context) {
    EXPECT_EQ(probe_->running.load(), 1) << context.id() << " overlaps another run";
    EXPECT_EQ(std::this_thread::get_id(), caller) << context.id();
  };
  EXPECT_EQ(Sweep(config, Dir("out"), 1).ran, 6);
  EXPECT_EQ(probe_->Calls(), GridIds(config));
  EXPECT_EQ(probe_->max_running.load(), 1);
}

TEST_F(SweepTest, ExtraFilesGoToTheRunsFolderAndStaleOnesAreCleared) {
  const ExperimentConfig config =
      Config("name: x\nkind: fake\nsettings:\n  verbose: true\ngrid:\n  seed: [1, 2]\n");
  Sweep(config, Dir("out"));
  EXPECT_EQ(test::ReadFile(Dir("out") / "files" / "seed=1" / "note.txt"), "seed=1\n");
  fs::remove(Dir("out") / "runs" / "seed=2.csv");
  scratch_.Write("out/files/seed=2/stale.txt", "from an interrupted attempt");
  Sweep(config, Dir("out"));
  EXPECT_FALSE(fs::exists(Dir("out") / "files" / "seed=2" / "stale.txt"));
  EXPECT_TRUE(fs::exists(Dir("out") / "files" / "seed=2" / "note.txt"));
}

TEST_F(SweepTest, AFolderOfAnotherExperimentIsRefused) {
  Sweep(Config(), Dir("out"));
  const ExperimentConfig changed =
      Config(std::string(kSweep).replace(std::string(kSweep).find("epochs: 4"), 9, "epochs: 5"));
  probe_->calls.clear();
  try {
    Sweep(changed, Dir("out"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("recorded with epochs=4, but the experiment gives epochs=5"));
  }
  EXPECT_TRUE(probe_->Calls().empty()) << "checked before anything runs";
}

TEST_F(SweepTest, StrayFilesAreNamedNotMerged) {
  const ExperimentConfig config = Config("name: s\nkind: fake\ngrid:\n  seed: [1, 2]\n");
  Sweep(config, Dir("out"));
  scratch_.Write("out/runs/seed=9.csv", "run,seed\nseed=9,9\n");
  Sweep(config, Dir("out"), 1, 1, 1, false, true);
  EXPECT_THAT(err_, HasSubstr("warning: 1 files in "));
  EXPECT_THAT(err_,
              HasSubstr("belong to no run of exp.yaml and were not merged (first: seed=9.csv)"));
  EXPECT_EQ(Ids(Results(Dir("out"))), (std::vector<std::string>{"seed=1", "seed=2"}));
}

TEST(SweepOptions, ValidateNamesTheField) {
  SweepOptions options;
  options.out_dir = "x";
  options.shard_index = 4;
  options.shard_count = 3;
  try {
    options.Validate();
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "SweepOptions.shard_index/shard_count: expected 1 <= K <= N, got 4/3");
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
