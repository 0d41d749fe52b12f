#include "sim/tasks/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "base/input_error.h"
#include "tests/support/random_bytes.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::sim {
namespace {

using ::ltldmp::test::ScratchDir;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

PoseTrajectory Sample() {
  PoseTrajectory t;
  t.duration_s = 0.1;
  t.poses.resize(3, 6);
  t.poses << 0.1, 0.2, 0.3, 0.0, 0.0, -1.5707963267948966,  //
      0.11, 0.21, 0.31, 0.1, 1e-17, -1.5,                   //
      0.12, 0.22, 0.32, 2.356194490192345, -0.01, -1.4;
  return t;
}

TEST(TrajectoryCsv, RoundTripIsBitExact) {
  const PoseTrajectory t = Sample();
  const std::string text = FormatTrajectoryCsv(t);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,x,y,z,roll,pitch,yaw");
  const PoseTrajectory back = ParseTrajectoryCsv(text, "demo.csv");
  EXPECT_EQ(back.duration_s, t.duration_s);
  EXPECT_EQ(back.poses, t.poses);

  const ScratchDir scratch;
  const std::filesystem::path path = scratch.path() / "demo.csv";
  WriteTrajectoryCsv(t, path);
  EXPECT_EQ(ReadTrajectoryCsv(path).poses, t.poses);
}

TEST(TrajectoryCsv, NonNumericFieldNamesFileLineAndColumn) {
  const std::string text = "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.05,0,abc,0,0,0,0\n";
  EXPECT_THAT(
      [&] { ParseTrajectoryCsv(text, "demo.csv"); },
      ThrowsMessage<TrajectoryFormatError>(
          "demo.csv:3:8: column 'y': expected a number, got 'abc'"));
}

TEST(TrajectoryCsv, NanIsRejectedWithItsPlace) {
  const std::string text = "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.05,0,0,0,nan,0,0\n";
  EXPECT_THAT([&] { ParseTrajectoryCsv(text, "demo.csv"); },
              ThrowsMessage<TrajectoryFormatError>(
                  "demo.csv:3:12: column 'roll': expected a finite number (no NaN or Inf), got "
                  "'nan'"));
}

TEST(TrajectoryCsv, WrongColumnCountIsRejected) {
  const std::string text = "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0\n";
  EXPECT_THAT([&] { ParseTrajectoryCsv(text, "demo.csv"); },
              ThrowsMessage<TrajectoryFormatError>(
                  HasSubstr("demo.csv:2: expected 7 fields like the header, got 6")));
}

TEST(TrajectoryCsv, WrongHeaderAndBadTimesAreRejected) {
  EXPECT_THAT([] { ParseTrajectoryCsv("x,y\n", "a.csv"); },
              ThrowsMessage<TrajectoryFormatError>(
                  "a.csv:1: header: expected 't,x,y,z,roll,pitch,yaw', got 'x,y'"));
  EXPECT_THAT(
      [] { ParseTrajectoryCsv("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0,1,0,0,0,0,0\n", "a.csv"); },
      ThrowsMessage<TrajectoryFormatError>(
          HasSubstr("a.csv:3: column 't': expected strictly increasing times, got 0 after 0")));
  EXPECT_THAT(
      [] { ParseTrajectoryCsv("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n", "a.csv"); },
      ThrowsMessage<TrajectoryFormatError>("a.csv: rows: expected at least 2 samples, got 1"));
  EXPECT_THAT(
      [] {
        ParseTrajectoryCsv(
            "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n0.3,0,0,0,0,0,0\n", "a.csv");
      },
      ThrowsMessage<TrajectoryFormatError>(HasSubstr("evenly spaced samples")));
}

TEST(TrajectoryCsv, MissingFileNamesThePath) {
  EXPECT_THAT([] { ReadTrajectoryCsv("/nonexistent/demo.csv"); },
              ThrowsMessage<TrajectoryFormatError>(HasSubstr("/nonexistent/demo.csv")));
}

TEST(TrajectoryCsv, WritingNonFiniteValuesIsRefused) {
  PoseTrajectory t = Sample();
  t.poses(1, 2) = std::nan("");
  EXPECT_THAT([&] { FormatTrajectoryCsv(t); },
              ThrowsMessage<base::InputError>(HasSubstr("finite")));
}

TEST(AuthorsDemo, RoundTripWritesStartStateAndRollout) {
  const ScratchDir scratch;
  const std::filesystem::path dir = scratch.path();
  const PoseTrajectory t = Sample();
  WriteAuthorsDemo(t, dir, 3);
  ASSERT_TRUE(std::filesystem::exists(dir / "start-state-3.txt"));
  ASSERT_TRUE(std::filesystem::exists(dir / "rollout-3.txt"));
  const PoseTrajectory back = ReadAuthorsDemo(dir, 3, t.duration_s);
  EXPECT_EQ(back.poses, t.poses);
  EXPECT_EQ(back.duration_s, t.duration_s);
}

TEST(AuthorsDemo, StartStateThatDisagreesWithTheRolloutIsReported) {
  const ScratchDir scratch;
  const std::filesystem::path dir = scratch.path();
  WriteAuthorsDemo(Sample(), dir, 0);
  std::ofstream(dir / "start-state-0.txt") << "9 0.2 0.3 0 0 -1.5707963267948966\n";
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 0, 0.1); },
              ThrowsMessage<TrajectoryFormatError>(HasSubstr(
                  "start-state-0.txt:1: field 1: expected the first row of rollout-0.txt, got 9")));
  std::ofstream(dir / "rollout-0.txt") << "1 2 3 4 5 6\n1 2 x 4 5 6\n";
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 0, 0.1); },
              ThrowsMessage<TrajectoryFormatError>(
                  HasSubstr("rollout-0.txt:2:5: field 3: expected a number, got 'x'")));
}

TEST(AuthorsDemo, AnExistingPairIsReplacedOnlyWhenAsked) {
  const ScratchDir scratch;
  const std::filesystem::path dir = scratch.path();
  const PoseTrajectory first = Sample();
  WriteAuthorsDemo(first, dir, 1);
  PoseTrajectory second = Sample();
  second.poses.array() += 0.5;
  EXPECT_THAT([&] { WriteAuthorsDemo(second, dir, 1); },
              ThrowsMessage<TrajectoryFormatError>(
                  "demo folder '" + dir.string() +
                  "': start-state-1.txt already exists; refusing to overwrite the pair (pass "
                  "--overwrite, or overwrite = true, to replace it)"));
  EXPECT_EQ(ReadAuthorsDemo(dir, 1, 0.1).poses, first.poses);
  WriteAuthorsDemo(second, dir, 2);  // another index of the same folder
  WriteAuthorsDemo(second, dir, 1, /*overwrite=*/true);
  EXPECT_EQ(ReadAuthorsDemo(dir, 1, 0.1).poses, second.poses);
  EXPECT_EQ(ReadAuthorsDemo(dir, 2, 0.1).poses, second.poses);
}

TEST(AuthorsDemo, ReadsTheStartStateInRowMajorOrderAndChecksItsSize) {
  const ScratchDir scratch;
  const std::filesystem::path dir = scratch.path();
  std::ofstream(dir / "rollout-0.txt") << "1 2 3 4 5 6\n7 8 9 10 11 12\n";
  std::ofstream(dir / "start-state-0.txt") << "# x y z\n1 2 3\n4 5 6\n";
  EXPECT_EQ(ReadAuthorsDemo(dir, 0, 1.0).poses.row(1)(5), 12.0);
  std::ofstream(dir / "start-state-0.txt") << "\n1 2 3\n4 5\n";
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 0, 1.0); },
              ThrowsMessage<TrajectoryFormatError>(
                  HasSubstr("start-state-0.txt:3: expected 3 numbers like line 2, got 2")));
  std::ofstream(dir / "start-state-0.txt") << "\n1 2 3 4 5\n";
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 0, 1.0); },
              ThrowsMessage<TrajectoryFormatError>(HasSubstr(
                  "start-state-0.txt:2: start state: expected 6 numbers, got 5 numbers")));
  std::ofstream(dir / "start-state-0.txt") << "1 2 3 4 5 6 7\n";
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 0, 1.0); },
              ThrowsMessage<TrajectoryFormatError>(HasSubstr(
                  "start-state-0.txt:1: start state: expected 6 numbers, got 7 numbers")));
  std::ofstream(dir / "rollout-0.txt") << "1 2 3 4 5 6 7\n";
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 0, 1.0); },
              ThrowsMessage<TrajectoryFormatError>(
                  HasSubstr("rollout-0.txt:1: row: expected 6 numbers, got 7 numbers")));
  EXPECT_THAT([&] { ReadAuthorsDemo(dir, 3, 1.0); },
              ThrowsMessage<TrajectoryFormatError>("demo folder '" + dir.string() +
                                                   "': missing start-state-3.txt"));
}

// A binary file given as a trajectory (CSV or the authors' format) is refused with a message
// that is safe to print.
TEST(TrajectoryCsv, BinaryFileGivesAPrintableMessage) {
  std::mt19937_64 random(9);
  const ScratchDir scratch;
  const std::filesystem::path dir = scratch.path();
  for (int trial = 0; trial < 200; ++trial) {
    const std::string bytes = ::ltldmp::test::RandomBytes(random, 1 + random() % 2000);
    std::string message;
    try {
      ParseTrajectoryCsv(bytes, "binary.csv");
      ADD_FAILURE() << "parsed random bytes";
    } catch (const TrajectoryFormatError& error) {
      message = error.what();
    }
    EXPECT_EQ(message.rfind("binary.csv:", 0), 0u) << message;
    EXPECT_FALSE(::ltldmp::test::HasControlBytes(message)) << message;
    EXPECT_LT(message.size(), 400u) << message;

    std::ofstream(dir / "rollout-0.txt", std::ios::binary) << bytes;
    std::ofstream(dir / "start-state-0.txt", std::ios::binary) << bytes;
    try {
      ReadAuthorsDemo(dir, 0, 1.0);
      ADD_FAILURE() << "read random bytes as a demonstration";
    } catch (const TrajectoryFormatError& error) {
      EXPECT_FALSE(::ltldmp::test::HasControlBytes(error.what())) << error.what();
    }
  }
  EXPECT_THAT([] { ParseTrajectoryCsv(std::string("t,x\0y\n", 6), "a.csv"); },
              ThrowsMessage<TrajectoryFormatError>(
                  "a.csv:1: header: expected 't,x,y,z,roll,pitch,yaw', got 't,x\\x00y'"));
}

}  // namespace
}  // namespace ltldmp::sim
