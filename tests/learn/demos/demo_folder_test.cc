#include "learn/demos/demo_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::learn::demos {
namespace {

using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ScratchDir;
using ::ltldmp::test::ThrowMessage;

// A folder of two valid 2-D pairs (T = 3) the tests then break one file of.
void WriteTwoPairs(const ScratchDir& dir) {
  dir.Write("start-state-0.txt", "0 0 1 1 0.5 0.5 0.2 0.2 0.8 0.8\n");
  dir.Write("rollout-0.txt", "0 0\n0.5 0.5\n1 1\n");
  dir.Write("start-state-1.txt", "0.1 0 1 0.9 0.5 0.4 0.3 0.2 0.7 0.8\n");
  dir.Write("rollout-1.txt", "0.1 0\n0.5 0.4\n1 0.9\n");
}

TEST(DemoFolder, RoundTripsGeneratedDemosExactly) {
  const ScratchDir dir;
  for (Task task : kAllTasks) {
    std::mt19937_64 rng(77);
    const std::vector<Demonstration> demos = GenerateDemonstrations(task, 4, 100, rng);
    const std::filesystem::path folder = dir.path() / std::string(TaskName(task));
    WriteDemonstrations2d(folder, demos);
    EXPECT_TRUE(std::filesystem::exists(folder / "start-state-3.txt"));
    EXPECT_TRUE(std::filesystem::exists(folder / "rollout-3.txt"));
    const std::vector<Demonstration> read = ReadDemonstrations2d(folder);
    ASSERT_EQ(read.size(), demos.size());
    for (std::size_t i = 0; i < demos.size(); ++i) {
      EXPECT_EQ(read[i].scene.Inputs(), demos[i].scene.Inputs()) << i;  // bit-exact
      EXPECT_EQ(read[i].trajectory, demos[i].trajectory) << i;
    }
  }
}

TEST(DemoFolder, WritesInputsOnOneLineAndOneSamplePerLine) {
  const ScratchDir dir;
  DemoRecord record;
  record.inputs = Eigen::VectorXd::LinSpaced(4, 0.0, 0.75);
  record.trajectory.resize(2, 3);
  record.trajectory << 0.1, 0.2, 0.3, -1.5, 2e-20, 1e10;
  WriteDemoFolder(dir.path() / "out", {record});
  std::ifstream start(dir.path() / "out" / "start-state-0.txt");
  std::ifstream rollout(dir.path() / "out" / "rollout-0.txt");
  std::string text((std::istreambuf_iterator<char>(start)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "0 0.25 0.5 0.75\n");
  text.assign((std::istreambuf_iterator<char>(rollout)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "0.1 0.2 0.3\n-1.5 2e-20 1e+10\n");
}

TEST(DemoFolder, ReadsTheAuthorsLayoutOfOnePointPerLine) {
  // numpy.savetxt(fmt='%5f') of the authors' avoid features: six points, one per line.
  const ScratchDir dir;
  dir.Write("start-state-0.txt",
            "0.050000 0.060000\n0.510000 0.520000\n0.500000 0.500000\n"
            "0.200000 0.300000\n0.400000 0.600000\n0.950000 0.960000\n");
  dir.Write("rollout-0.txt", "0.050000 0.060000\r\n# a comment\n\n0.950000 0.960000\r\n");
  const std::vector<DemoRecord> records = ReadDemoFolder(dir.path());
  ASSERT_EQ(records.size(), 1u);
  ASSERT_EQ(records[0].inputs.size(), 12);
  EXPECT_EQ(records[0].inputs(2), 0.51);
  ASSERT_EQ(records[0].trajectory.rows(), 2);
  EXPECT_EQ(records[0].trajectory(1, 1), 0.96);

  const Scene2d scene = SceneFromAuthorsInputs(Task::kAvoid, records[0].inputs);
  EXPECT_EQ(scene.start, Eigen::Vector2d(0.05, 0.06));
  EXPECT_EQ(scene.goal, Eigen::Vector2d(0.95, 0.96));
  EXPECT_EQ(scene.objects[0], Eigen::Vector2d(0.5, 0.5));    // attractor
  EXPECT_EQ(scene.objects[1], Eigen::Vector2d(0.51, 0.52));  // avoid point
  EXPECT_EQ(scene.objects[2], Eigen::Vector2d(0.2, 0.3));    // distractor 1

  // As a 2-D folder it is refused, with a pointer to the mapping.
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { ReadDemonstrations2d(dir.path()); }),
                    {"start-state-0.txt: expected 10 values", "got 12", "SceneFromAuthorsInputs"});
}

TEST(DemoFolder, MapsTheAuthorsPatrolSteadyAndSlowStartStates) {
  const Eigen::VectorXd patrol = Eigen::VectorXd::LinSpaced(16, 0.0, 15.0);
  const Scene2d p = SceneFromAuthorsInputs(Task::kPatrol, patrol);
  EXPECT_EQ(p.start, Eigen::Vector2d(0, 1));
  EXPECT_EQ(p.goal, Eigen::Vector2d(14, 15));
  EXPECT_EQ(p.objects[0], Eigen::Vector2d(6, 7));  // attractor 1
  EXPECT_EQ(p.objects[1], Eigen::Vector2d(2, 3));  // patrol 1
  EXPECT_EQ(p.objects[2], Eigen::Vector2d(4, 5));  // patrol 2
  const Eigen::VectorXd slow = Eigen::VectorXd::LinSpaced(10, 0.0, 9.0);
  for (Task task : {Task::kSteady, Task::kSlow}) {
    const Scene2d s = SceneFromAuthorsInputs(task, slow);
    EXPECT_EQ(s.start, Eigen::Vector2d(0, 1));
    EXPECT_EQ(s.goal, Eigen::Vector2d(8, 9));
    EXPECT_EQ(s.objects[0], Eigen::Vector2d(2, 3));
    EXPECT_EQ(s.objects[1], Eigen::Vector2d(4, 5));
    EXPECT_EQ(s.objects[2], Eigen::Vector2d(6, 7));
  }
  EXPECT_EQ(ThrowMessage([&] { SceneFromAuthorsInputs(Task::kPatrol, slow); }),
            "SceneFromAuthorsInputs: the authors' patrol start state has 16 values (8 points), "
            "got 10");
}

TEST(DemoFolder, MissingFolderAndEmptyFolderAreNamed) {
  const ScratchDir dir;
  const std::string missing = (dir.path() / "nope").string();
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { ReadDemoFolder(dir.path() / "nope"); }),
            "demo folder '" + missing + "': does not exist");
  dir.Write("notes.txt", "not a demo\n");
  ExpectContainsAll(
      ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
      {"demo folder '" + dir.path().string() + "': no demonstrations", "start-state-0.txt"});
  ExpectContainsAll(ThrowMessage([&] { ReadDemoFolder(dir.path() / "notes.txt"); }),
                    {"not a directory"});
}

TEST(DemoFolder, MissingFileOfAPairIsNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  std::filesystem::remove(dir.path() / "rollout-1.txt");
  ExpectContainsAll(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
                    {"missing rollout-1.txt", "numbered 0..1 without gaps", "start-state-1.txt"});
}

TEST(DemoFolder, GapInTheNumberingIsNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("start-state-3.txt", "0 0 1 1 0.5 0.5 0.2 0.2 0.8 0.8\n");
  dir.Write("rollout-3.txt", "0 0\n0.5 0.5\n1 1\n");
  ExpectContainsAll(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
                    {"missing start-state-2.txt", "numbered 0..3", "start-state-3.txt"});
}

TEST(DemoFolder, WrongFieldCountNamesFileAndLine) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-1.txt", "0.1 0\n0.5 0.4 7\n1 0.9\n");
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-1.txt").string() + ":2: expected 2 numbers like line 1, got 3");
}

TEST(DemoFolder, BadNumberNamesFileLineAndField) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("start-state-1.txt", "0.1 0 1 0.9 0.5 0.4 0.3 0.2x 0.7 0.8\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "start-state-1.txt").string() +
                ":1:25: field 8: expected a number, got '0.2x'");
}

TEST(DemoFolder, NonFiniteNumberIsRefused) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-0.txt", "0 0\n\n0.5 nan\n1 1\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-0.txt").string() +
                ":3:5: field 2: expected a finite number (no NaN or Inf), got 'nan'");
  dir.Write("rollout-0.txt", "0 0\n0.5 1e999\n1 1\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-0.txt").string() +
                ":2:5: field 2: expected a number within the range of a double (magnitude "
                "2.2e-308 to 1.8e308 or 0), got '1e999'");
}

TEST(DemoFolder, InconsistentLengthIsNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-1.txt", "0.1 0\n1 0.9\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-1.txt").string() +
                ": 2 samples (lines), expected 3 like rollout-0.txt");
}

TEST(DemoFolder, InconsistentDimensionAndInputCountAreNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-1.txt", "0.1 0 0\n0.5 0.4 0\n1 0.9 0\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-1.txt").string() +
                ": 3 coordinates per line, expected 2 like rollout-0.txt");
  WriteTwoPairs(dir);
  dir.Write("start-state-1.txt", "0.1 0 1 0.9\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "start-state-1.txt").string() +
                ": 4 values, expected 10 like start-state-0.txt");
}

TEST(DemoFolder, EmptyFileIsNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("start-state-0.txt", "# nothing\n\n");
  EXPECT_EQ(ThrowMessage([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "start-state-0.txt").string() +
                ": no numbers (the file is empty or only comments)");
}

TEST(DemoFolder, AcceptsAPlusSignAndIgnoresOtherFiles) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-0.txt", "+0 0\n0.5 +0.5\n1 1\n");
  dir.Write("rollout-01.txt", "garbage\n");  // leading zero: not a pair file
  dir.Write("README", "demos\n");
  const std::vector<DemoRecord> records = ReadDemoFolder(dir.path());
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].trajectory(1, 1), 0.5);
}

TEST(DemoFolder, WriteRefusesAFolderThatHoldsDemosUnlessAskedToOverwrite) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  std::mt19937_64 rng(1);
  const auto demos = GenerateDemonstrations(Task::kAvoid, 1, 10, rng);
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { WriteDemonstrations2d(dir.path(), demos); }),
            "demo folder '" + dir.path().string() +
                "': already holds demonstrations (start-state-0.txt); write into a new or empty "
                "folder, or pass overwrite = true to replace them");
  EXPECT_EQ(ReadDemonstrations2d(dir.path()).size(), 2u);  // untouched

  // Overwriting replaces the set: the second pair of the old one is gone.
  WriteDemonstrations2d(dir.path(), demos, /*overwrite=*/true);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "start-state-1.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "rollout-1.txt"));
  const std::vector<Demonstration> read = ReadDemonstrations2d(dir.path());
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].trajectory, demos[0].trajectory);
  EXPECT_EQ(read[0].scene.Inputs(), demos[0].scene.Inputs());

  std::vector<DemoRecord> records = {ToRecord(demos[0]), ToRecord(demos[0])};
  records[1].trajectory *= 2;
  EXPECT_THROW(WriteDemoFolder(dir.path(), records), base::InputError);
  WriteDemoFolder(dir.path(), records, /*overwrite=*/true);
  const std::vector<DemoRecord> back = ReadDemoFolder(dir.path());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].trajectory, records[1].trajectory);
}

TEST(DemoFolder, WriteRefusesInconsistentOrNonFiniteRecords) {
  const ScratchDir dir;
  DemoRecord a{Eigen::VectorXd::Zero(10), Eigen::MatrixXd::Zero(5, 2)};
  DemoRecord b{Eigen::VectorXd::Zero(10), Eigen::MatrixXd::Zero(4, 2)};
  EXPECT_EQ(ThrowMessage<base::InputError>([&] {
              WriteDemoFolder(dir.path() / "x", {a, b});
            }),
            "WriteDemoFolder: record 1 has a 4 x 2 trajectory, expected 5 x 2 like record 0");
  b.trajectory = Eigen::MatrixXd::Zero(5, 2);
  b.inputs(3) = std::nan("");
  EXPECT_EQ(ThrowMessage([&] {
              WriteDemoFolder(dir.path() / "x", {a, b});
            }),
            "WriteDemoFolder: record 1 has a non-finite input");
  EXPECT_EQ(ThrowMessage([&] { WriteDemoFolder(dir.path() / "x", {}); }),
            "WriteDemoFolder: no records to write");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x"));
}

TEST(DemoFolder, FromRecordChecksTheShape) {
  EXPECT_EQ(ThrowMessage([] {
              FromRecord({Eigen::VectorXd::Zero(10), Eigen::MatrixXd::Zero(5, 3)});
            }),
            "FromRecord: expected a T x 2 trajectory (T >= 1), got 5 x 3");
  EXPECT_EQ(ThrowMessage([] {
              FromRecord({Eigen::VectorXd::Zero(9), Eigen::MatrixXd::Zero(5, 2)});
            }),
            "Scene2d::FromInputs: expected 10 values (start, goal, o1, o2, o3 as x y pairs), "
            "got 9");
}

}  // namespace
}  // namespace ltldmp::learn::demos
