#pragma once
// The authors' demonstration folder format with Eigen types: for i = 0..n-1 a folder holds
//   start-state-i.txt  the scene inputs: blank-separated numbers, read in row-major order (the
//                      authors' numpy.savetxt wrote one object per line, "x y";
//                      WriteDemoFolder writes them on one line);
//   rollout-i.txt      the trajectory: T lines of D blank-separated coordinates.
// Reading, writing, the messages and the overwrite rule are base/demo_folder.h's (sim/ reads
// and writes the same format through it); this file turns its numbers into Eigen records and
// 2-D demonstrations. Every error names the file and, where there is one, the 1-based line and
// column; found text is shown escaped (base::Quote).

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "base/input_error.h"
#include "learn/demos/tasks.h"

namespace ltldmp::learn::demos {

// One demonstration as stored in a folder, without interpretation.
struct DemoRecord {
  Eigen::VectorXd inputs;      // the numbers of start-state-i.txt
  Eigen::MatrixXd trajectory;  // T x D, the rows of rollout-i.txt
};

// Reads every pair in `folder` (base::ReadDemoFolder). The pairs must be numbered 0..n-1
// without gaps (n >= 1); every line of a file must have as many numbers as its first line;
// every number must parse completely and be finite; all rollouts must have the same T and D and
// all start states the same number of values. Other files in the folder are ignored. Throws
// base::InputError whose message names the folder or the file (and line), what was expected
// and what was found.
std::vector<DemoRecord> ReadDemoFolder(const std::filesystem::path& folder);

// Writes records 0..n-1 (n >= 1) into `folder` (created if missing), numbers in the shortest
// form that reads back exactly (base::WriteDemoFolder). Throws base::InputError for no records,
// records of different shapes or non-finite values (naming the record), when the folder already
// holds a start-state-*.txt or rollout-*.txt and `overwrite` is false, or when a file cannot be
// written. With `overwrite`, every pair file of the folder is removed first, so no pair of a
// larger earlier set remains.
void WriteDemoFolder(const std::filesystem::path& folder, const std::vector<DemoRecord>& records,
                     bool overwrite = false);

// Demonstration <-> record, with the inputs in Scene2d::Inputs() order.
DemoRecord ToRecord(const Demonstration& demo);
// Throws base::InputError when the record does not have Scene2d::kNumInputs inputs or a
// T x 2 trajectory (T >= 1).
Demonstration FromRecord(const DemoRecord& record);

// ReadDemoFolder + FromRecord; a record that is not a 2-D scene is a base::InputError naming
// its files.
std::vector<Demonstration> ReadDemonstrations2d(const std::filesystem::path& folder);
// ToRecord + WriteDemoFolder (same overwrite rule).
void WriteDemonstrations2d(const std::filesystem::path& folder,
                           const std::vector<Demonstration>& demos, bool overwrite = false);

// The scene of a start state written by the authors' data_gen/curve_funcs.py, whose points
// come in a task-specific order:
//   avoid   start, avoid point, attractor, distractor 1, distractor 2, goal       (12 values)
//   patrol  start, patrol 1, patrol 2, attractor 1, attractor 2, distractor 1,
//           distractor 2, goal                                                     (16 values)
//   steady, slow  start, attractor, distractor 1, distractor 2, goal               (10 values)
// Mapped to o1 = (first) attractor; o2 = avoid point / patrol 1 / distractor 1; o3 =
// distractor 1 (avoid) / patrol 2 / distractor 2; the rest is dropped. Throws
// base::InputError when the number of values does not match the task.
Scene2d SceneFromAuthorsInputs(Task task, const Eigen::VectorXd& inputs);

}  // namespace ltldmp::learn::demos
