#pragma once
// The authors' demonstration folder format, read and written in this one place for learn/ (2-D
// demonstration sets) and sim/ (one tool trajectory per index). For i = 0..n-1 a folder holds
//   start-state-i.txt  the inputs: blank-separated numbers, read in row-major order (the
//                      authors' numpy.savetxt wrote one object per line, "x y"; the writers here
//                      put them on one line);
//   rollout-i.txt      the trajectory: T lines of D blank-separated coordinates.
// Files are read as base/numeric_table.h's blank-separated tables: blank lines are skipped, `#`
// starts a comment (as numpy.loadtxt), CR before LF is ignored, every number must be finite, and
// every error names the file and, where there is one, the 1-based line and column. Numbers are
// written in the shortest form that reads back as the same double (base::FormatShortest), one
// line per trajectory sample, whatever the locale; each file is written atomically
// (base::WriteFileAtomically).
//
// One overwrite rule for every writer: existing demonstrations are never replaced unless the
// caller asks (`overwrite`). A pair file is a file named start-state-<i>.txt or rollout-<i>.txt
// with i written without leading zeros and of at most 9 digits; other files are ignored.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace ltldmp::base {

/// The numbers of one pair of files, without interpretation.
struct DemoPair {
  std::vector<double> inputs;      // the numbers of start-state-i.txt, in row-major order
  std::size_t rows = 0;            // T, samples (lines) of rollout-i.txt
  std::size_t cols = 0;            // D, coordinates per sample
  std::vector<double> trajectory;  // rows * cols values, row-major: sample t is [t * cols, ...)
  // Where the numbers were found, for the callers' own messages: the 1-based line of the first
  // number of each file. Set by the readers, ignored by the writers.
  int inputs_line = 0;
  int trajectory_line = 0;
};

/// "start-state-<index>.txt" and "rollout-<index>.txt".
std::string DemoStartStateName(std::size_t index);
std::string DemoRolloutName(std::size_t index);

/// Reads pair `index` of `folder` (no other file of the folder is looked at). Throws InputError
/// when the folder or a file is missing or unreadable, a file holds no numbers, a line has
/// another number of fields than the first or a field is not a finite number (file:line:column).
DemoPair ReadDemoPair(const std::filesystem::path& folder, std::size_t index);

/// Reads every pair of `folder`. The pairs must be numbered 0..n-1 without gaps (n >= 1), and
/// all must have the same number of inputs and the same T and D. Throws InputError as
/// ReadDemoPair, and naming the folder or the file, what was expected and what was found, for a
/// missing folder, a folder without pairs, a missing file of a pair and a pair of another shape.
std::vector<DemoPair> ReadDemoFolder(const std::filesystem::path& folder);

/// Writes `pair` as pair `index` of `folder` (created if missing); other pairs of the folder are
/// left as they are. Throws InputError, before writing anything, when start-state-<index>.txt or
/// rollout-<index>.txt exists and `overwrite` is false (naming the file), when `folder` is not a
/// directory, and when the pair has no inputs, an empty trajectory or a non-finite value; and
/// when a file cannot be written. A trajectory.size() other than rows * cols is a programmer
/// error (aborts).
void WriteDemoPair(const std::filesystem::path& folder, std::size_t index, const DemoPair& pair,
                   bool overwrite = false);

/// Writes `pairs` as pairs 0..n-1 (n >= 1) of `folder` (created if missing). Refuses (InputError,
/// before writing anything) when the folder already holds a pair file, unless `overwrite`, in
/// which case every pair file there is removed first, so no pair of a larger earlier set remains.
/// Throws InputError also for no pairs, pairs of different shapes, a pair as WriteDemoPair
/// refuses it (naming it "record <i>"), and when a file cannot be written or removed.
void WriteDemoFolder(const std::filesystem::path& folder, const std::vector<DemoPair>& pairs,
                     bool overwrite = false);

}  // namespace ltldmp::base
