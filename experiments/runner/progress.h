#pragma once
// What a sweep prints while it runs. On a terminal one status line, redrawn in place with '\r'
// at most about ten times a second:
//   [12/160] 3 running, eta 00:41  task=avoid,mode=train,seed=3 (epoch 50/200)
// plus a permanent line for every failed run. Elsewhere (a log file, a cluster job's output) no
// redrawing: one line per finished run, so the log reads top to bottom. All methods are
// thread-safe; runs report from the worker threads.

#include <functional>
#include <map>
#include <mutex>
#include <ostream>
#include <string>

#include "experiments/runner/result_store.h"

namespace ltldmp::experiments::runner {

class ProgressReporter {
 public:
  struct Options {
    bool terminal = false;  // redraw one line (true) or print one line per run (false)
    int width = 0;          // terminal columns; the status line is cut to fit; 0: no limit
    // Seconds on a monotonic clock; tests pass a fake one.
    std::function<double()> now;
  };

  // `total` runs to account for, of which `already_done` finished before (skipped ones).
  ProgressReporter(std::ostream& err, Options options, int total, int already_done);

  void Started(int index, const std::string& id);
  void Progress(int index, double fraction, const std::string& text);
  void Finished(int index, const std::string& id, RunStatus status, const std::string& failure,
                double seconds);
  // Removes the status line from the terminal; call once after the last run.
  void Close();

  // "mm:ss", or "h:mm:ss" from an hour on.
  static std::string FormatDuration(double seconds);

 private:
  struct Active {
    std::string id;
    double fraction = 0;
    std::string text;
  };

  void DrawLocked(bool force);
  std::string StatusLineLocked() const;

  std::ostream& err_;
  Options options_;
  const int total_;
  const double start_;
  std::mutex mutex_;
  int done_;
  int finished_here_ = 0;          // finished in this process, for the eta
  std::map<int, Active> running_;  // by grid index: the first entry is the oldest run
  double last_draw_ = -1e300;
  bool line_shown_ = false;
};

}  // namespace ltldmp::experiments::runner
