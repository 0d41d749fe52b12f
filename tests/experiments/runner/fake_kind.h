#pragma once
// A fake experiment kind for the runner's tests: its metrics are simple functions of its
// settings (so expected values are known), and chosen seeds throw or fail, so resume and failure
// recording can be observed. A probe counts the calls and lets a test hold runs back or make
// them meet (tests/experiments/runner/sync.h), so parallelism and interruption are observed
// through events, never through sleeps.

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/runner/experiment_kind.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments::runner::test {

// The shared fixture folder of tests/experiments/, under the name these tests use.
using ::ltldmp::test::ScratchDir;

// What the fake kind observed; shared by all its runs (thread-safe).
struct FakeProbe {
  std::mutex mutex;
  std::vector<std::string> calls;   // run ids, in call order
  std::atomic<int> running{0};      // runs inside `run` now, this one included
  std::atomic<int> max_running{0};  // the most there ever were
  // Called first thing by every run, on the run's thread, after `running` counts it. Tests
  // hold runs back or make them meet here. Set it before the sweep starts; empty: nothing.
  std::function<void(const RunContext&)> on_run;

  std::vector<std::string> Calls() {
    std::lock_guard<std::mutex> lock(mutex);
    return calls;
  }
};

// Kind "fake". Settings: task (avoid|patrol|slow, default avoid), mode (train|adversarial,
// default train), seed (int, 0), epochs (int, 3), lr (double, 0.5), verbose (bool, false),
// throw_seed (int, -1: the run with this seed throws), fail_seed (int, -1: returns a failure).
// With verbose, writes note.txt (the run id) into its output folder. Metrics:
// score = seed * lr + epochs (%.6g), label = task/mode, epochs_run. Log: epoch,loss for epochs
// rows. `validate` rejects epochs < 1.
ExperimentKind FakeKind(std::shared_ptr<FakeProbe> probe);

// The whole file as text ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace ltldmp::experiments::runner::test
