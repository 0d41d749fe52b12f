#include "base/demo_folder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::base {
namespace {

namespace fs = std::filesystem;
using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ScratchDir;
using ::ltldmp::test::ThrowMessage;

constexpr int kNumTrials = 60;

std::uint64_t Bits(double v) {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof(u));
  return u;
}

std::vector<std::uint64_t> Bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> bits;
  for (double v : values) bits.push_back(Bits(v));
  return bits;
}

// A finite double of any magnitude and sign: often an edge of the range, else a random
// mantissa times 10^[-320, 308].
double RandomValue(std::mt19937_64& rng) {
  static const double kSpecial[] = {0.0,
                                    -0.0,
                                    std::numeric_limits<double>::denorm_min(),
                                    -std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::min(),
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::lowest(),
                                    std::numeric_limits<double>::epsilon(),
                                    1.0 / 3.0,
                                    -123456789.125,
                                    0.1};
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  switch (rng() % 4) {
    case 0:
      return kSpecial[rng() % (sizeof(kSpecial) / sizeof(kSpecial[0]))];
    case 1:
      return unit(rng);
    default: {
      const int exponent = static_cast<int>(rng() % 629) - 320;
      const double v = unit(rng) * std::pow(10.0, exponent);
      return std::isfinite(v) ? v : 1.0;
    }
  }
}

DemoPair RandomPair(std::mt19937_64& rng, std::size_t inputs, std::size_t rows, std::size_t cols) {
  DemoPair pair;
  for (std::size_t k = 0; k < inputs; ++k) pair.inputs.push_back(RandomValue(rng));
  pair.rows = rows;
  pair.cols = cols;
  for (std::size_t k = 0; k < rows * cols; ++k) pair.trajectory.push_back(RandomValue(rng));
  return pair;
}

void ExpectSameNumbers(const DemoPair& read, const DemoPair& written) {
  EXPECT_EQ(Bits(read.inputs), Bits(written.inputs));
  EXPECT_EQ(read.rows, written.rows);
  EXPECT_EQ(read.cols, written.cols);
  EXPECT_EQ(Bits(read.trajectory), Bits(written.trajectory));
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

DemoPair SmallPair(double scale) {
  DemoPair pair;
  pair.inputs = {scale, 2 * scale};
  pair.rows = 2;
  pair.cols = 2;
  pair.trajectory = {0, 0, scale, scale};
  return pair;
}

// A folder of two valid pairs (2 inputs, T = 3, D = 2) the tests then break one file of.
void WriteTwoPairs(const ScratchDir& dir) {
  dir.Write("start-state-0.txt", "0 1\n");
  dir.Write("rollout-0.txt", "0 0\n0.5 0.5\n1 1\n");
  dir.Write("start-state-1.txt", "2 3\n");
  dir.Write("rollout-1.txt", "0.1 0\n0.5 0.4\n1 0.9\n");
}

TEST(DemoFolder, RoundTripsSeededRandomFoldersBitExactly) {
  std::mt19937_64 rng(20240519);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const ScratchDir dir;
    const std::size_t count = 1 + rng() % 5;
    const std::size_t inputs = 1 + rng() % 20;
    const std::size_t rows = 1 + rng() % 40;
    const std::size_t cols = 1 + rng() % 8;
    std::vector<DemoPair> pairs;
    for (std::size_t i = 0; i < count; ++i) pairs.push_back(RandomPair(rng, inputs, rows, cols));
    WriteDemoFolder(dir.path() / "set", pairs);
    const std::vector<DemoPair> read = ReadDemoFolder(dir.path() / "set");
    ASSERT_EQ(read.size(), count) << trial;
    for (std::size_t i = 0; i < count; ++i) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " pair " + std::to_string(i));
      ExpectSameNumbers(read[i], pairs[i]);
      EXPECT_EQ(read[i].inputs_line, 1);
      EXPECT_EQ(read[i].trajectory_line, 1);
    }
  }
}

TEST(DemoFolder, RoundTripsSeededRandomPairsBitExactly) {
  std::mt19937_64 rng(7);
  const ScratchDir dir;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const std::size_t index = rng() % 1000;
    const DemoPair pair = RandomPair(rng, 1 + rng() % 12, 1 + rng() % 30, 1 + rng() % 7);
    WriteDemoPair(dir.path(), index, pair, /*overwrite=*/true);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ExpectSameNumbers(ReadDemoPair(dir.path(), index), pair);
  }
}

TEST(DemoFolder, WritesInputsOnOneLineAndOneSamplePerLine) {
  const ScratchDir dir;
  DemoPair pair;
  pair.inputs = {0, 0.25, 0.5, 0.75};
  pair.rows = 2;
  pair.cols = 3;
  pair.trajectory = {0.1, 0.2, 0.3, -1.5, 2e-20, 1e10};
  WriteDemoPair(dir.path(), 4, pair);
  EXPECT_EQ(ReadText(dir.path() / "start-state-4.txt"), "0 0.25 0.5 0.75\n");
  EXPECT_EQ(ReadText(dir.path() / "rollout-4.txt"), "0.1 0.2 0.3\n-1.5 2e-20 1e+10\n");
  EXPECT_EQ(dir.List(), (std::vector<std::string>{"rollout-4.txt", "start-state-4.txt"}));
  EXPECT_EQ(DemoStartStateName(12), "start-state-12.txt");
  EXPECT_EQ(DemoRolloutName(0), "rollout-0.txt");
}

TEST(DemoFolder, ReadsRowMajorInputsCommentsCarriageReturnsAndLines) {
  // numpy.savetxt of the authors: one point per line; comments and blank lines anywhere.
  const ScratchDir dir;
  dir.Write("start-state-0.txt", "# features\n0.050000 0.060000\r\n\n0.51 0.52\n+1 -2e-3 # c\n");
  dir.Write("rollout-0.txt", "\n\n0.05 0.06\r\n# a comment\n0.95 0.96\r\n");
  const DemoPair pair = ReadDemoPair(dir.path(), 0);
  EXPECT_EQ(pair.inputs, (std::vector<double>{0.05, 0.06, 0.51, 0.52, 1, -2e-3}));
  EXPECT_EQ(pair.rows, 2u);
  EXPECT_EQ(pair.cols, 2u);
  EXPECT_EQ(pair.trajectory, (std::vector<double>{0.05, 0.06, 0.95, 0.96}));
  EXPECT_EQ(pair.inputs_line, 2);
  EXPECT_EQ(pair.trajectory_line, 3);
  ASSERT_EQ(ReadDemoFolder(dir.path()).size(), 1u);
}

TEST(DemoFolder, WritingAnExistingPairIsRefusedUnlessAsked) {
  const ScratchDir dir;
  WriteDemoPair(dir.path(), 2, SmallPair(1));
  const std::string start = ReadText(dir.path() / "start-state-2.txt");
  const std::string rollout = ReadText(dir.path() / "rollout-2.txt");
  EXPECT_EQ(ThrowMessage<InputError>([&] { WriteDemoPair(dir.path(), 2, SmallPair(5)); }),
            "demo folder '" + dir.path().string() +
                "': start-state-2.txt already exists; refusing to overwrite the pair (pass "
                "--overwrite, or overwrite = true, to replace it)");
  EXPECT_EQ(ReadText(dir.path() / "start-state-2.txt"), start);
  EXPECT_EQ(ReadText(dir.path() / "rollout-2.txt"), rollout);

  // Either file of the pair is enough, and nothing is written when refused.
  fs::remove(dir.path() / "start-state-2.txt");
  ExpectContainsAll(ThrowMessage<InputError>([&] { WriteDemoPair(dir.path(), 2, SmallPair(5)); }),
                    {"rollout-2.txt already exists", "--overwrite"});
  EXPECT_FALSE(fs::exists(dir.path() / "start-state-2.txt"));

  // Another index is another pair.
  WriteDemoPair(dir.path(), 3, SmallPair(3));
  ExpectSameNumbers(ReadDemoPair(dir.path(), 3), SmallPair(3));

  WriteDemoPair(dir.path(), 2, SmallPair(5), /*overwrite=*/true);
  ExpectSameNumbers(ReadDemoPair(dir.path(), 2), SmallPair(5));
  ExpectSameNumbers(ReadDemoPair(dir.path(), 3), SmallPair(3));
}

TEST(DemoFolder, WritingIntoAFolderWithPairsIsRefusedUnlessAsked) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  const std::vector<DemoPair> before = ReadDemoFolder(dir.path());
  EXPECT_EQ(ThrowMessage<InputError>([&] { WriteDemoFolder(dir.path(), {SmallPair(7)}); }),
            "demo folder '" + dir.path().string() +
                "': already holds demonstrations (start-state-0.txt); write into a new or empty "
                "folder, or pass overwrite = true to replace them");
  const std::vector<DemoPair> after = ReadDemoFolder(dir.path());
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) ExpectSameNumbers(after[i], before[i]);

  // One stray rollout file counts as well.
  const ScratchDir other;
  other.Write("rollout-7.txt", "1 2\n");
  ExpectContainsAll(
      ThrowMessage<InputError>([&] { WriteDemoFolder(other.path(), {SmallPair(7)}); }),
      {"already holds demonstrations (rollout-7.txt)"});
}

TEST(DemoFolder, OverwritingAFolderRemovesThePairsOfALargerEarlierSet) {
  const ScratchDir dir;
  std::vector<DemoPair> five;
  for (int i = 0; i < 5; ++i) five.push_back(SmallPair(i + 1));
  WriteDemoFolder(dir.path(), five);
  dir.Write("README", "kept\n");
  dir.Write("rollout-01.txt", "not a pair file\n");

  const std::vector<DemoPair> two = {SmallPair(10), SmallPair(20)};
  WriteDemoFolder(dir.path(), two, /*overwrite=*/true);
  EXPECT_EQ(dir.List(),
            (std::vector<std::string>{"README", "rollout-0.txt", "rollout-01.txt", "rollout-1.txt",
                                      "start-state-0.txt", "start-state-1.txt"}));
  const std::vector<DemoPair> read = ReadDemoFolder(dir.path());
  ASSERT_EQ(read.size(), 2u);
  ExpectSameNumbers(read[0], two[0]);
  ExpectSameNumbers(read[1], two[1]);
}

TEST(DemoFolder, AFolderWithoutPairFilesIsWrittenWithoutOverwrite) {
  const ScratchDir dir;
  dir.Write("notes.txt", "a folder of notes\n");
  dir.Write("start-state-x.txt", "not a pair file\n");
  WriteDemoFolder(dir.path(), {SmallPair(1)});
  ASSERT_EQ(ReadDemoFolder(dir.path()).size(), 1u);
  EXPECT_EQ(ReadText(dir.path() / "notes.txt"), "a folder of notes\n");
}

TEST(DemoFolder, RaggedLineNamesFileAndLine) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-1.txt", "0.1 0\n0.5 0.4 7\n1 0.9\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-1.txt").string() + ":2: expected 2 numbers like line 1, got 3");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoPair(dir.path(), 1); }),
            (dir.path() / "rollout-1.txt").string() + ":2: expected 2 numbers like line 1, got 3");
}

TEST(DemoFolder, NonNumberNamesFileLineAndColumn) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("start-state-1.txt", "# x y\n2  3x\n");
  EXPECT_EQ(
      ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
      (dir.path() / "start-state-1.txt").string() + ":2:4: field 2: expected a number, got '3x'");
}

TEST(DemoFolder, NonFiniteValueIsRefused) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-0.txt", "0 0\n\n0.5 inf\n1 1\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoPair(dir.path(), 0); }),
            (dir.path() / "rollout-0.txt").string() +
                ":3:5: field 2: expected a finite number (no NaN or Inf), got 'inf'");
}

TEST(DemoFolder, MissingFileOfAPairIsNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  fs::remove(dir.path() / "rollout-1.txt");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
            "demo folder '" + dir.path().string() +
                "': missing rollout-1.txt (pairs must be numbered 0..1 without gaps, since the "
                "folder has start-state-1.txt)");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoPair(dir.path(), 1); }),
            "demo folder '" + dir.path().string() + "': missing rollout-1.txt");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoPair(dir.path(), 4); }),
            "demo folder '" + dir.path().string() + "': missing start-state-4.txt");
}

TEST(DemoFolder, GapInTheNumberingIsNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("start-state-3.txt", "0 1\n");
  dir.Write("rollout-3.txt", "0 0\n0.5 0.5\n1 1\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
            "demo folder '" + dir.path().string() +
                "': missing start-state-2.txt (pairs must be numbered 0..3 without gaps, since "
                "the folder has start-state-3.txt)");
  // One pair is read on its own, whatever the others.
  EXPECT_EQ(ReadDemoPair(dir.path(), 3).rows, 3u);
}

TEST(DemoFolder, EmptyFileMissingFolderAndFolderWithoutPairsAreNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("start-state-0.txt", "# nothing\n\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoPair(dir.path(), 0); }),
            (dir.path() / "start-state-0.txt").string() +
                ": no numbers (the file is empty or only comments)");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path() / "nope"); }),
            "demo folder '" + (dir.path() / "nope").string() + "': does not exist");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoPair(dir.path() / "nope", 0); }),
            "demo folder '" + (dir.path() / "nope").string() + "': does not exist");
  const ScratchDir empty;
  empty.Write("notes.txt", "no demos\n");
  ExpectContainsAll(ThrowMessage<InputError>([&] { ReadDemoFolder(empty.path()); }),
                    {"': no demonstrations (expected start-state-0.txt and rollout-0.txt"});
  ExpectContainsAll(ThrowMessage<InputError>([&] { ReadDemoFolder(empty.path() / "notes.txt"); }),
                    {"notes.txt': not a directory"});
}

TEST(DemoFolder, PairsOfAnotherShapeAreNamed) {
  const ScratchDir dir;
  WriteTwoPairs(dir);
  dir.Write("rollout-1.txt", "0.1 0\n1 0.9\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-1.txt").string() +
                ": 2 samples (lines), expected 3 like rollout-0.txt");
  dir.Write("rollout-1.txt", "0.1 0 0\n0.5 0.4 0\n1 0.9 0\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "rollout-1.txt").string() +
                ": 3 coordinates per line, expected 2 like rollout-0.txt");
  WriteTwoPairs(dir);
  dir.Write("start-state-1.txt", "2\n3\n4\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { ReadDemoFolder(dir.path()); }),
            (dir.path() / "start-state-1.txt").string() +
                ": 3 values, expected 2 like start-state-0.txt");
}

TEST(DemoFolder, WritersRefuseBadPairsBeforeWritingAnything) {
  const ScratchDir dir;
  const fs::path folder = dir.path() / "x";
  EXPECT_EQ(ThrowMessage<InputError>([&] { WriteDemoFolder(folder, {}); }),
            "WriteDemoFolder: no records to write");
  DemoPair longer = SmallPair(1);
  longer.rows = 3;
  longer.trajectory.resize(6, 0.0);
  EXPECT_EQ(ThrowMessage<InputError>([&] {
              WriteDemoFolder(folder, {SmallPair(1), longer});
            }),
            "WriteDemoFolder: record 1 has a 3 x 2 trajectory, expected 2 x 2 like record 0");
  DemoPair more_inputs = SmallPair(1);
  more_inputs.inputs.push_back(1);
  EXPECT_EQ(ThrowMessage<InputError>([&] {
              WriteDemoFolder(folder, {SmallPair(1), more_inputs});
            }),
            "WriteDemoFolder: record 1 has 3 inputs, expected 2 like record 0");
  DemoPair nan = SmallPair(1);
  nan.trajectory[3] = std::nan("");
  EXPECT_EQ(ThrowMessage<InputError>([&] {
              WriteDemoFolder(folder, {SmallPair(1), nan});
            }),
            "WriteDemoFolder: record 1 has a non-finite trajectory value");
  DemoPair inf = SmallPair(1);
  inf.inputs[0] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(ThrowMessage<InputError>([&] { WriteDemoPair(folder, 6, inf); }),
            "WriteDemoPair: pair 6 has a non-finite input");
  DemoPair empty;
  EXPECT_EQ(ThrowMessage<InputError>([&] { WriteDemoPair(folder, 0, empty); }),
            "WriteDemoPair: pair 0 needs at least one input and a trajectory of at least 1 x 1, "
            "got 0 inputs and 0 x 0");
  EXPECT_FALSE(fs::exists(folder));

  dir.Write("file", "not a folder\n");
  EXPECT_EQ(ThrowMessage<InputError>([&] { WriteDemoPair(dir.path() / "file", 0, SmallPair(1)); }),
            "demo folder '" + (dir.path() / "file").string() + "': exists and is not a directory");
}

TEST(DemoFolderDeathTest, ATrajectoryOfAnotherSizeThanItsShapeIsAProgrammerError) {
  const ScratchDir dir;
  DemoPair pair = SmallPair(1);
  pair.trajectory.pop_back();
  EXPECT_DEATH(WriteDemoPair(dir.path(), 0, pair),
               "internal error at .*check 'pair.trajectory.size\\(\\) == pair.rows \\* "
               "pair.cols' failed: left is 3, right is 4");
}

}  // namespace
}  // namespace ltldmp::base
