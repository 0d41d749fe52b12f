#pragma once
// Reading and writing 6-D tool trajectories: our CSV (header `t,x,y,z,roll,pitch,yaw`, one row
// per sample, t in seconds from 0) and the authors' demo folder format (`start-state-<i>.txt`:
// the first pose, one line of 6 numbers; `rollout-<i>.txt`: T lines of 6 numbers; whitespace
// separated). Readers check everything a hand-edited file can get wrong and name file:line and
// the field in the message; both formats are read as base/numeric_table.h's tables, and the
// authors' folders through base/demo_folder.h, the reader and writer learn/ uses too, so a
// number means the same and is reported the same way everywhere.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "sim/robot/execute.h"

namespace ltldmp::sim {

/// Bad trajectory text: "<file>:<line>: <what>: expected <expected>, got <got>", for a bad
/// number "<file>:<line>:<column>: column 'x': expected a number, got '...'" (see
/// base::ParseNumericTable); found text is shown escaped (base::Quote).
class TrajectoryFormatError : public base::InputError {
 public:
  using base::InputError::InputError;
};

/// CSV text of a trajectory; t of row i is duration_s * i / (T - 1). Numbers are the shortest
/// text that reads back as the same double (base::FormatShortest), whatever the locale.
/// Throws base::InputError if poses is not T x 6 with T >= 2 or holds non-finite values.
std::string FormatTrajectoryCsv(const PoseTrajectory& trajectory);

/// Parses CSV text; `name` is the file name used in messages. Requires the exact header, 7
/// finite numbers per row, at least 2 rows, t starting at 0 and strictly increasing, evenly
/// spaced within 1e-6 s. duration_s is the last t. Throws TrajectoryFormatError.
PoseTrajectory ParseTrajectoryCsv(const std::string& text, const std::string& name);

/// File versions of the two above; throw TrajectoryFormatError also when the file cannot be
/// opened or written ("<path>: cannot open ...").
void WriteTrajectoryCsv(const PoseTrajectory& trajectory, const std::filesystem::path& path);
PoseTrajectory ReadTrajectoryCsv(const std::filesystem::path& path);

/// Writes `start-state-<index>.txt` (the first pose) and `rollout-<index>.txt` into `directory`
/// (created if missing) through base/demo_folder.h, which reads and writes the format for
/// learn/ as well. The format has no time column; the reader takes duration_s from its caller.
/// Throws base::InputError as FormatTrajectoryCsv; TrajectoryFormatError, before writing
/// anything, when either file of the pair exists and `overwrite` is false (naming the file),
/// or when a file cannot be written. Other indices of the folder are left as they are.
/// index >= 0 (a negative index is a programmer error: aborts).
void WriteAuthorsDemo(const PoseTrajectory& trajectory, const std::filesystem::path& directory,
                      int index, bool overwrite = false);

/// Reads `rollout-<index>.txt` from `directory` (T x 6, T >= 2) and checks that
/// `start-state-<index>.txt` (6 numbers, read in row-major order) equals its first row within
/// 1e-9. Throws TrajectoryFormatError with file:line. index >= 0 (else aborts).
PoseTrajectory ReadAuthorsDemo(const std::filesystem::path& directory, int index,
                               double duration_s);

}  // namespace ltldmp::sim
