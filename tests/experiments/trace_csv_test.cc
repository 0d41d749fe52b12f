#include "experiments/trace_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "tests/support/error_message.h"
#include "tests/support/random_bytes.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Writes `content` to a file and reads it back; the file's path is in every error message.
class TraceCsvTest : public ::testing::Test {
 protected:
  TraceData Read(const std::string& content) {
    scratch_.Write("trace.csv", content);
    return ReadTraceCsv(path_);
  }
  // The message of the base::InputError that reading `content` throws ("" if none).
  std::string ErrorOf(const std::string& content) {
    SCOPED_TRACE("content:\n" + content);
    return ::ltldmp::test::ThrowMessage<base::InputError>([&] { Read(content); });
  }
  const std::string& path() const { return path_; }

 private:
  ::ltldmp::test::ScratchDir scratch_;
  const std::string path_ = (scratch_.path() / "trace.csv").string();
};

TEST_F(TraceCsvTest, ReadsScalarAndVectorSignalsInHeaderOrder) {
  // Vector components in any column order; signals ordered by their first column.
  const TraceData data = Read("t,p.1,p.0\n0,10,20\n0.5,11,21\n");
  ASSERT_EQ(data.signature.signals().size(), 2u);
  EXPECT_EQ(data.signature.signals()[0].name, "t");
  EXPECT_EQ(data.signature.signals()[0].dim, 1);
  EXPECT_EQ(data.signature.signals()[1].name, "p");
  EXPECT_EQ(data.signature.signals()[1].dim, 2);
  EXPECT_TRUE(data.signature.constants().empty());
  ASSERT_EQ(data.trace.length(), 2);
  EXPECT_EQ(data.trace.signals[0](1, 0), 0.5);
  EXPECT_EQ(data.trace.signals[1](0, 0), 20);  // p.0
  EXPECT_EQ(data.trace.signals[1](0, 1), 10);  // p.1
  EXPECT_EQ(data.trace.signals[1](1, 0), 21);
  EXPECT_EQ(data.trace.signals[1](1, 1), 11);
}

TEST_F(TraceCsvTest, AcceptsCrlfSpacesTrailingBlankLinesAndByteOrderMark) {
  const TraceData data = Read("\xEF\xBB\xBFp.0 , p.1\r\n 1e-3,+2 \t\r\n-0.25,3.5E2\r\n\r\n  \n\n");
  ASSERT_EQ(data.trace.length(), 2);
  EXPECT_EQ(data.signature.signals()[0].name, "p");
  EXPECT_EQ(data.trace.signals[0](0, 0), 1e-3);
  EXPECT_EQ(data.trace.signals[0](0, 1), 2);
  EXPECT_EQ(data.trace.signals[0](1, 0), -0.25);
  EXPECT_EQ(data.trace.signals[0](1, 1), 350);
}

TEST_F(TraceCsvTest, ReadsNumbersExactly) {
  // 17 significant digits must come back as the same double.
  const TraceData data = Read("p\n0.10000000000000001\n2.2250738585072014e-308\n");
  EXPECT_EQ(data.trace.signals[0](0, 0), 0.1);
  EXPECT_EQ(data.trace.signals[0](1, 0), 2.2250738585072014e-308);
}

TEST_F(TraceCsvTest, ParsesFromAStreamWithTheGivenSourceName) {
  std::istringstream in("p\n1\nx\n");
  try {
    ParseTraceCsv(in, "inline.csv");
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_THAT(std::string(e.what()), StartsWith("inline.csv:3: column 1 ('p'): "));
  }
}

TEST_F(TraceCsvTest, MalformedNumberNamesFileLineAndColumn) {
  const std::string message = ErrorOf("p.0,p.1\n0,1\n0,1.5abc\n");
  EXPECT_EQ(message, path() + ":3: column 2 ('p.1'): expected a number, got '1.5abc'");
}

TEST_F(TraceCsvTest, TextWhereANumberBelongsIsAnError) {
  EXPECT_THAT(ErrorOf("a,b\n1,x\n"), HasSubstr(":2: column 2 ('b'): expected a number, got 'x'"));
  EXPECT_THAT(ErrorOf("a\n--1\n"), HasSubstr("got '--1'"));
  EXPECT_THAT(ErrorOf("a\n0x10\n"), HasSubstr("got '0x10'"));
  EXPECT_THAT(ErrorOf("a\n1 2\n"), HasSubstr("got '1 2'"));
}

TEST_F(TraceCsvTest, OutOfRangeNumberIsAnError) {
  EXPECT_THAT(ErrorOf("a\n1e999\n"),
              AllOf(HasSubstr(":2: column 1 ('a'): expected a number within the range of a "
                              "double"),
                    HasSubstr("got '1e999'")));
}

TEST_F(TraceCsvTest, NanAndInfAreErrors) {
  for (const std::string value : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity"}) {
    EXPECT_EQ(ErrorOf("p,q\n0,0\n1," + value + "\n"),
              path() + ":3: column 2 ('q'): expected a finite number (no NaN or Inf), got '" +
                  value + "'")
        << value;
  }
}

TEST_F(TraceCsvTest, EmptyFieldIsAnError) {
  EXPECT_EQ(ErrorOf("p.0,p.1\n1,\n"),
            path() + ":2: column 2 ('p.1'): expected a number, got an empty field");
  EXPECT_EQ(ErrorOf("p.0,p.1\n , 2\n"),
            path() + ":2: column 1 ('p.0'): expected a number, got an empty field");
}

TEST_F(TraceCsvTest, WrongFieldCountIsAnError) {
  EXPECT_EQ(ErrorOf("p.0,p.1\n1,2\n1,2,3\n"),
            path() + ":3: expected 2 fields as in the header, got 3");
  EXPECT_EQ(ErrorOf("p.0,p.1\n1\n"), path() + ":2: expected 2 fields as in the header, got 1");
}

TEST_F(TraceCsvTest, MissingVectorComponentIsAnError) {
  EXPECT_EQ(ErrorOf("p.0,p.2\n1,2\n"),
            path() +
                ":1: vector signal 'p' has no column 'p.1': expected components "
                "contiguous from 0 (p.0 to p.2), got p.0, p.2");
  EXPECT_THAT(ErrorOf("q.1\n1\n"), HasSubstr("vector signal 'q' has no column 'q.0'"));
}

TEST_F(TraceCsvTest, DuplicateColumnIsAnError) {
  EXPECT_EQ(ErrorOf("p.0,p.1,p.0\n1,2,3\n"),
            path() +
                ":1: column 3 ('p.0'): duplicate column, expected each name once, got "
                "'p.0' again after column 1 ('p.0')");
  EXPECT_THAT(ErrorOf("t,t\n1,2\n"),
              HasSubstr(":1: column 2 ('t'): duplicate column, expected each name once"));
}

TEST_F(TraceCsvTest, ScalarAndVectorWithOneNameIsAnError) {
  EXPECT_THAT(ErrorOf("p.0,p\n1,2\n"),
              AllOf(HasSubstr(":1: column 2 ('p'): signal 'p' is used both as a scalar and as a "
                              "vector (column 1 ('p.0'))"),
                    HasSubstr("expected either one column 'p' or columns 'p.0', 'p.1', ...")));
}

TEST_F(TraceCsvTest, BadColumnNameIsAnError) {
  for (const std::string name : {"1p", "p.x", "p.01", "p.-1", "p.0.1", "my signal", "p."}) {
    EXPECT_THAT(ErrorOf("a," + name + "\n1,2\n"),
                AllOf(StartsWith(path() + ":1: column 2 ('" + name +
                                 "'): expected a column name "
                                 "NAME"),
                      HasSubstr("got '" + name + "'")))
        << name;
  }
  EXPECT_THAT(ErrorOf("a,,b\n1,2,3\n"),
              HasSubstr(":1: column 2: expected a column name, got an empty field"));
}

TEST_F(TraceCsvTest, EmptyFileIsAnError) {
  EXPECT_EQ(ErrorOf(""), path() +
                             ": empty file: expected a header row naming the columns (e.g. "
                             "'p.0,p.1')");
  EXPECT_THAT(ErrorOf("\n\n"), HasSubstr(":1: expected a header row naming the columns"));
}

TEST_F(TraceCsvTest, HeaderWithoutDataIsAnEmptyTrace) {
  const std::string expected =
      path() + ": empty trace: expected at least one data row after the header, got none";
  EXPECT_EQ(ErrorOf("p.0,p.1\n"), expected);
  EXPECT_EQ(ErrorOf("p.0,p.1"), expected);
  EXPECT_EQ(ErrorOf("p.0,p.1\r\n\r\n\n"), expected);
}

TEST_F(TraceCsvTest, BlankLineInsideTheDataIsAnError) {
  EXPECT_THAT(ErrorOf("p\n1\n\n2\n"),
              HasSubstr(":3: blank line inside the data: expected blank lines only after the "
                        "last row, got one before the data on line 4"));
}

TEST_F(TraceCsvTest, UnreadableFileIsAnError) {
  const std::string missing =
      (std::filesystem::temp_directory_path() / "ltldmp_no_such_dir_for_tests" / "missing.csv")
          .string();
  try {
    ReadTraceCsv(missing);
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot read trace file '" + missing + "': No such file or directory");
  }
  ::ltldmp::test::ScratchDir scratch;
  try {
    ReadTraceCsv(scratch.path());
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read trace file '" + scratch.path().string() +
                                         "': expected a CSV file, got a directory");
  }
}

// A binary file given as a trace is refused with a message that is safe to print: found text
// is escaped (base::Quote), and cut when long.
TEST_F(TraceCsvTest, BinaryFileGivesAPrintableMessage) {
  std::mt19937_64 random(5);
  for (int trial = 0; trial < 200; ++trial) {
    const std::string message = ErrorOf(test::RandomBytes(random, 1 + random() % 2000));
    EXPECT_THAT(message, StartsWith(path() + ":"));
    EXPECT_FALSE(test::HasControlBytes(message)) << message;
    // Two found texts of at most 60 bytes, each byte shown as at most 4 characters.
    EXPECT_LT(message.size(), path().size() + 800) << message;
  }
  // A NUL in a header name, and a 0xFF byte in a number, are shown escaped.
  EXPECT_THAT(ErrorOf(std::string("p\0q\n1\n", 6)), HasSubstr("got 'p\\x00q'"));
  EXPECT_EQ(ErrorOf("p\n1\xFF\n"), path() + ":2: column 1 ('p'): expected a number, got '1\\xff'");
}

}  // namespace
}  // namespace ltldmp::experiments
