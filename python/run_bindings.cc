// ltldmp._ltldmp.run_experiment: `ltldmp run` from Python, with the command line's runner and
// experiment kinds (experiments/runner/run_command.h, experiments/cli.h). Progress goes to the
// process's stderr as on the command line; python/ltldmp/__init__.py reads results.csv.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <iostream>
#include <mutex>
#include <sstream>
#include <streambuf>
#include <string>

#include "experiments/cli.h"
#include "experiments/runner/config.h"
#include "experiments/runner/run_command.h"
#include "python/bindings.h"

namespace ltldmp::python {
namespace {

namespace py = pybind11;

// Writes through to another stream buffer and keeps a copy, so the error lines of a failed run
// can go into the Python exception while the progress still reaches stderr.
class TeeBuffer : public std::streambuf {
 public:
  explicit TeeBuffer(std::streambuf* through) : through_(through) {}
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
    return through_->sputn(s, n);
  }
  int sync() override { return through_->pubsync(); }

 private:
  std::streambuf* through_;
  mutable std::mutex mutex_;
  std::string copy_;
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

// Runs the experiment; returns (exit code, results folder, table text). Raises ValueError for a
// bad experiment file or arguments (the command line's exit codes 1 and 2).
py::tuple RunExperiment(const std::string& file, const std::string& out, int jobs,
                        const std::string& shard, bool retry_failed) {
  experiments::runner::RunArgs args;
  args.experiment_file = file;
  args.out_dir = out;
  args.jobs = jobs;
  args.shard = shard;
  args.retry_failed = retry_failed;
  const std::vector<experiments::runner::ExperimentKind>& kinds = experiments::ExperimentKinds();
  std::ostringstream table;
  TeeBuffer tee(std::cerr.rdbuf());
  std::ostream err(&tee);
  int code = 0;
  std::string folder = out;
  {
    py::gil_scoped_release release;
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
  }
  if (code == experiments::kExitUsageError || code == experiments::kExitInputError) {
    throw py::value_error(ErrorLines(tee.text()));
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
