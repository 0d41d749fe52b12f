// ltldmp._ltldmp._run_experiment: `ltldmp run` from Python, with the command line's runner and
// experiment kinds (experiments/runner/run_command.h, experiments/cli.h). Progress goes to
// sys.stderr, one line per run; python/ltldmp/experiments.py reads results.csv.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <streambuf>
#include <string>
#include <thread>

#include "experiments/cli.h"
#include "experiments/runner/config.h"
#include "experiments/runner/run_command.h"
#include "python/bindings.h"

namespace ltldmp::python {
namespace {

namespace py = pybind11;

// The runner's progress and error stream: complete lines go to Python's sys.stderr (so a
// notebook shows them; the GIL is taken per line, from whichever runner thread wrote it), and a
// copy is kept so the error lines of a failed run can go into the Python exception.
class PythonStderrBuffer : public std::streambuf {
 public:
  std::string text() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return copy_;
  }

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::lock_guard<std::mutex> lock(mutex_);
    copy_.append(s, static_cast<size_t>(n));
    pending_.append(s, static_cast<size_t>(n));
    const size_t end = pending_.rfind('\n');
    if (end != std::string::npos) {
      Write(pending_.substr(0, end + 1));
      pending_.erase(0, end + 1);
    }
    return n;
  }
  int sync() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_.empty()) Write(pending_);
    pending_.clear();
    return 0;
  }

 private:
  static void Write(const std::string& text) {
    py::gil_scoped_acquire gil;
    try {
      const py::object stderr_stream = py::module_::import("sys").attr("stderr");
      if (stderr_stream.is_none()) {
        std::cerr << text << std::flush;
        return;
      }
      stderr_stream.attr("write")(text);
      stderr_stream.attr("flush")();
    } catch (const py::error_already_set&) {
      std::cerr << text << std::flush;  // a closed or broken sys.stderr
    }
  }

  mutable std::mutex mutex_;
  std::string copy_;
  std::string pending_;
};

// The lines of `text` that start with "error: ", without that prefix.
std::string ErrorLines(const std::string& text) {
  std::istringstream lines(text);
  std::string line, errors;
  while (std::getline(lines, line)) {
    if (line.rfind("error: ", 0) == 0) errors += (errors.empty() ? "" : "\n") + line.substr(7);
  }
  return errors.empty() ? text : errors;
}

// Runs `work` on a thread of its own while this (the calling, main) thread waits without the
// GIL and checks for signals every 50 ms: Python runs its SIGINT handler only on the main
// thread, between bytecodes, so a C++ call that holds the main thread to its end would ignore
// Ctrl-C until then. On KeyboardInterrupt (or any exception of a signal handler) `stop` is set
// and the wait goes on until `work` returns; then the exception is raised.
template <typename Work>
void RunInterruptibly(std::atomic<bool>& stop, Work&& work) {
  std::promise<void> done_promise;
  std::future<void> done = done_promise.get_future();
  std::thread worker([&] {
    try {
      work();
      done_promise.set_value();
    } catch (...) {
      done_promise.set_exception(std::current_exception());
    }
  });
  std::optional<py::error_already_set> interrupted;
  {
    py::gil_scoped_release release;
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted.emplace();  // takes the exception out of the interpreter
        stop = true;
      }
    }
  }
  worker.join();
  done.get();
  if (interrupted) throw *interrupted;
}

// Runs the experiment; returns (exit code, results folder, table text). Raises ValueError for a
// bad experiment file or arguments (the command line's exit codes 1 and 2). Ctrl-C: no further
// run starts, the runs in progress finish and are recorded, results.csv is merged, and then the
// KeyboardInterrupt is raised.
py::tuple RunExperiment(const std::string& file, const std::string& out, int jobs,
                        const std::string& shard, bool retry_failed) {
  experiments::runner::RunArgs args;
  args.experiment_file = file;
  args.out_dir = out;
  args.jobs = jobs;
  args.shard = shard;
  args.retry_failed = retry_failed;
  std::atomic<bool> stop{false};
  args.stop = &stop;
  const std::vector<experiments::runner::ExperimentKind>& kinds = experiments::ExperimentKinds();
  std::ostringstream table;
  PythonStderrBuffer stderr_buffer;
  std::ostream err(&stderr_buffer);
  int code = 0;
  std::string folder = out;
  RunInterruptibly(stop, [&] {
    experiments::runner::ProgressReporter::Options progress;
    progress.terminal = false;  // one line per run: a notebook or log shows no '\r' redraws
    code = experiments::runner::RunExperiment(args, kinds, table, err, progress);
    err.flush();
    if (folder.empty() && code != experiments::kExitUsageError) {
      try {
        folder = "results/" + experiments::runner::LoadExperimentConfig(file, kinds).name;
      } catch (const std::exception&) {
        // The run already reported what is wrong with the file.
      }
    }
  });
  if (code == experiments::kExitUsageError || code == experiments::kExitInputError) {
    throw py::value_error(ErrorLines(stderr_buffer.text()));
  }
  return py::make_tuple(code, folder, table.str());
}

}  // namespace

void BindRun(py::module_& m) {
  m.def("_run_experiment", &RunExperiment, py::arg("file"), py::arg("out"), py::arg("jobs"),
        py::arg("shard"), py::arg("retry_failed"),
        "`ltldmp run`: (exit code, results folder, table text). Use ltldmp.run.");
}

}  // namespace ltldmp::python
