#include "learn/nn/mlp_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "learn/nn/mlp.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::learn::nn {
namespace {

namespace fs = std::filesystem;
using ::ltldmp::test::ExpectContainsAll;

// A fresh empty folder per test, removed afterwards.
class MlpIoTest : public ::testing::Test {
 protected:
  fs::path Path(const std::string& name) const { return scratch_.path() / name; }

  fs::path Write(const std::string& name, const std::string& text) const {
    return scratch_.Write(name, text);
  }

  // The MlpFileError of loading `text` from a file (a test failure if it loads).
  MlpFileError LoadError(const std::string& text, const std::string& name = "net.txt") const {
    const fs::path path = Write(name, text);
    try {
      LoadMlp(path);
    } catch (const MlpFileError& error) {
      EXPECT_EQ(error.path(), path.string());
      return error;
    }
    ADD_FAILURE() << "loaded:\n" << text;
    return MlpFileError("", 0, "");
  }

  const ::ltldmp::test::ScratchDir scratch_;
};

Mlp RandomMlp(const MlpShape& shape, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return Mlp(shape, rng);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines, size_t count) {
  std::string text;
  for (size_t i = 0; i < count && i < lines.size(); ++i) text += lines[i] + "\n";
  return text;
}

// 2 -> 1 -> 2: W0 = [0.5 -0.25], b0 = [0.1], W1 = [3; -4], b1 = [1e-300, -0].
Mlp SmallMlp() {
  Eigen::VectorXd p(7);
  p << 0.5, -0.25, 0.1, 3, -4, 1e-300, -0.0;
  return Mlp(MlpShape{2, {1}, 2}, p);
}

// The exact text of SmallMlp(): every number with 17 significant digits, W row by row.
constexpr const char* kSmallMlpText =
    "ltldmp-mlp 1\n"
    "inputs 2\n"
    "hidden 1 1\n"
    "outputs 2\n"
    "layer 0 weight 1 2\n"
    "0.5 -0.25\n"
    "layer 0 bias 1\n"
    "0.10000000000000001\n"
    "layer 1 weight 2 1\n"
    "3\n"
    "-4\n"
    "layer 1 bias 2\n"
    "1e-300 -0\n"
    "end\n";

TEST_F(MlpIoTest, TextFormatIsAsDocumented) {
  EXPECT_EQ(MlpToText(SmallMlp()), kSmallMlpText);
  const Mlp loaded = MlpFromText(kSmallMlpText, "<memory>");
  EXPECT_EQ(loaded.shape(), SmallMlp().shape());
  EXPECT_EQ(loaded.parameters(), SmallMlp().parameters());
  EXPECT_TRUE(std::signbit(loaded.bias(1)[1]));  // -0 keeps its sign
}

TEST_F(MlpIoTest, SaveThenLoadGivesBitIdenticalParametersAndOutputs) {
  const Mlp mlp = RandomMlp(MlpShape{10, {64, 64}, 60}, 17);
  const fs::path path = Path("trained.txt");
  SaveMlp(mlp, path);
  const Mlp loaded = LoadMlp(path);
  EXPECT_EQ(loaded.shape(), mlp.shape());
  EXPECT_EQ(loaded.parameters(), mlp.parameters());  // exact, entry by entry

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-3, 3);
  Eigen::MatrixXd x(10, 32);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = uniform(rng);
  EXPECT_EQ(loaded.Forward(x), mlp.Forward(x));
}

TEST_F(MlpIoTest, ExtremeValuesRoundTrip) {
  const double values[] = {std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::epsilon(),
                           1.0 / 3.0,
                           -0.0,
                           123456789012345678.0};
  Eigen::VectorXd p(7);
  for (int i = 0; i < 7; ++i) p[i] = values[i];
  const Mlp mlp(MlpShape{2, {1}, 2}, p);
  SaveMlp(mlp, Path("extreme.txt"));
  const Mlp loaded = LoadMlp(Path("extreme.txt"));
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(loaded.parameters()[i], values[i]) << i;
    EXPECT_EQ(std::signbit(loaded.parameters()[i]), std::signbit(values[i])) << i;
  }
}

TEST_F(MlpIoTest, SaveReplacesAtomicallyAndLeavesNoTemporaryFile) {
  const fs::path path = Path("net.txt");
  SaveMlp(RandomMlp(MlpShape{3, {4}, 2}, 1), path);
  const Mlp second = RandomMlp(MlpShape{3, {5, 5}, 2}, 2);
  SaveMlp(second, path);
  EXPECT_EQ(scratch_.List(), std::vector<std::string>{"net.txt"});
  EXPECT_EQ(LoadMlp(path).parameters(), second.parameters());
}

TEST_F(MlpIoTest, SaveCreatesMissingFolders) {
  const fs::path path = Path("missing") / "net.txt";
  SaveMlp(SmallMlp(), path);
  EXPECT_EQ(LoadMlp(path).parameters(), SmallMlp().parameters());
}

TEST_F(MlpIoTest, SaveBelowARegularFileNamesThePathAndLeavesNothing) {
  const fs::path file = Write("plain.txt", "not a folder\n");
  const fs::path path = file / "net.txt";
  try {
    SaveMlp(SmallMlp(), path);
    ADD_FAILURE() << "saved below a regular file";
  } catch (const MlpFileError& error) {
    EXPECT_EQ(error.line(), 0);
    ExpectContainsAll(error.what(),
                      {path.string() + ": ", "cannot write the network file", "Not a directory"});
  }
  EXPECT_EQ(scratch_.List(), std::vector<std::string>{"plain.txt"});
}

TEST_F(MlpIoTest, LoadOfAMissingFileOrAFolderNamesThePath) {
  const fs::path path = Path("absent.txt");
  try {
    LoadMlp(path);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const MlpFileError& error) {
    ExpectContainsAll(error.what(),
                      {path.string(), "cannot open for reading", "No such file or directory"});
  }
  try {
    LoadMlp(scratch_.path());
    ADD_FAILURE() << "loaded a folder";
  } catch (const MlpFileError& error) {
    ExpectContainsAll(error.what(),
                      {scratch_.path().string(), "expected a network file, got a folder"});
  }
}

TEST_F(MlpIoTest, WrongMagicNamesFileAndLine) {
  const MlpFileError error = LoadError("hello world\ninputs 2\n");
  EXPECT_EQ(error.line(), 1);
  ExpectContainsAll(error.what(),
                    {"net.txt:1: ", "expected the magic line 'ltldmp-mlp 1'", "got 'hello world'"});
  const MlpFileError version = LoadError("ltldmp-mlp 2\n");
  ExpectContainsAll(version.what(), {"net.txt:1: ", "unsupported format version 2, expected 1"});
  const MlpFileError empty = LoadError("");
  ExpectContainsAll(empty.what(),
                    {"net.txt:1: ", "unexpected end of file", "expected the magic line"});
}

TEST_F(MlpIoTest, EveryTruncationIsAnErrorAtTheMissingLine) {
  const std::vector<std::string> lines = Lines(kSmallMlpText);
  ASSERT_EQ(lines.size(), 14u);
  for (size_t kept = 0; kept < lines.size(); ++kept) {
    const MlpFileError error = LoadError(Join(lines, kept));
    EXPECT_EQ(error.line(), static_cast<int>(kept) + 1) << "kept " << kept << " lines";
    ExpectContainsAll(error.what(),
                      {"net.txt:" + std::to_string(kept + 1) + ": ", "unexpected end of file"});
  }
  const MlpFileError before_end = LoadError(Join(lines, 13));
  ExpectContainsAll(before_end.what(), {"net.txt:14: ", "expected 'end'"});

  // Cut inside a row: the row is short.
  const Mlp mlp = RandomMlp(MlpShape{3, {4}, 2}, 5);
  const std::string text = MlpToText(mlp);
  const size_t row_end = text.find('\n', text.find("layer 0 weight")) + 1;  // header done
  const size_t cut = text.find(' ', row_end) + 1;  // keep one number and a space of row 0
  const MlpFileError short_row = LoadError(text.substr(0, cut));
  ExpectContainsAll(
      short_row.what(),
      {"net.txt:6: ", "expected 3 numbers in row 0 of layer 0 weight (4 x 3)", "got 1"});
}

TEST_F(MlpIoTest, CorruptLinesNameFileLineAndWhatWasExpected) {
  const std::vector<std::string> good = Lines(kSmallMlpText);
  struct Corruption {
    int line;  // 1-based line to replace
    std::string replacement;
    std::vector<std::string> message_parts;
  };
  const std::vector<Corruption> corruptions = {
      {2, "inputs 0", {"expected a width >= 1 after 'inputs', got '0'"}},
      {2, "input 2", {"expected 'inputs <width>', got 'input 2'"}},
      {3, "hidden 2 1", {"expected 2 hidden widths after the count, got 1"}},
      {3, "hidden 1 x", {"expected an integer >= 1 as hidden width 0, got 'x'"}},
      {4, "outputs 2 3", {"expected 'outputs <width>', got 'outputs 2 3'"}},
      {5, "layer 0 weight 2 2", {"expected 'layer 0 weight 1 2', got 'layer 0 weight 2 2'"}},
      {6, "0.5 abc", {"entry 1 of row 0 of layer 0 weight (1 x 2): expected a number, got 'abc'"}},
      {6,
       "0.5 nan",
       {"entry 1 of row 0 of layer 0 weight (1 x 2): expected a finite number (no NaN or Inf), got "
        "'nan'"}},
      {6,
       "0.5 1e999",
       {"entry 1 of row 0 of layer 0 weight (1 x 2): expected a number within the range of a "
        "double",
        "got '1e999'"}},
      {6, "0.5 -0.25 1", {"expected 2 numbers in row 0 of layer 0 weight (1 x 2), got 3"}},
      {7, "layer 0 biases 1", {"expected 'layer 0 bias 1'"}},
      {13, "1e-300", {"expected 2 numbers in layer 1 bias, got 1"}},
      {14, "the end", {"expected 'end', got 'the end'"}},
  };
  for (const Corruption& c : corruptions) {
    std::vector<std::string> lines = good;
    lines[c.line - 1] = c.replacement;
    const MlpFileError error = LoadError(Join(lines, lines.size()));
    EXPECT_EQ(error.line(), c.line) << c.replacement;
    ExpectContainsAll(error.what(), {"net.txt:" + std::to_string(c.line) + ": "});
    for (const std::string& part : c.message_parts) ExpectContainsAll(error.reason(), {part});
  }
  const MlpFileError trailing = LoadError(std::string(kSmallMlpText) + "\n0.5\n");
  EXPECT_EQ(trailing.line(), 16);
  ExpectContainsAll(trailing.what(), {"expected nothing after 'end', got '0.5'"});
  const MlpFileError huge =
      LoadError("ltldmp-mlp 1\ninputs 10\nhidden 2 100000 100000\noutputs 3\n", "huge.txt");
  ExpectContainsAll(huge.what(), {"huge.txt:4: ", "bad network shape", "expected at most"});
}

TEST_F(MlpIoTest, ToleratesWindowsLineEndingsAndTrailingBlankLines) {
  std::string text;
  for (const std::string& line : Lines(kSmallMlpText)) text += line + "\r\n";
  EXPECT_EQ(LoadMlp(Write("crlf.txt", text + "\r\n\n")).parameters(), SmallMlp().parameters());
}

TEST(MlpFileError, KeepsItsParts) {
  const MlpFileError error("a/b.txt", 7, "expected x, got y");
  EXPECT_STREQ(error.what(), "a/b.txt:7: expected x, got y");
  EXPECT_EQ(error.path(), "a/b.txt");
  EXPECT_EQ(error.line(), 7);
  EXPECT_EQ(error.reason(), "expected x, got y");
  EXPECT_STREQ(MlpFileError("c.txt", 0, "gone").what(), "c.txt: gone");
}

}  // namespace
}  // namespace ltldmp::learn::nn
