#include "base/numeric_table.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "tests/support/random_bytes.h"

namespace ltldmp::base {
namespace {

using Separator = NumericTableFormat::Separator;

NumericTableFormat Csv(std::vector<std::string> header = {}) {
  NumericTableFormat format;
  format.header = std::move(header);
  return format;
}

NumericTableFormat Blanks() {
  NumericTableFormat format;
  format.separator = Separator::kBlanks;
  return format;
}

// The message of the InputError that parsing `text` throws ("" if none).
std::string ErrorOf(const std::string& text, const NumericTableFormat& format) {
  try {
    ParseNumericTable(text, "t.txt", format);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::string Shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

TEST(NumericTable, ReadsACsvTableUnderItsHeader) {
  const NumericTable table = ParseNumericTable(
      "\xEF\xBB\xBFt, x\r\n0,1.5\r\n\r\n 0.25 ,-2e-3\n  \n0.5,+7", "t.csv", Csv({"t", "x"}));
  EXPECT_EQ(table.columns, 2u);
  EXPECT_EQ(table.rows, (std::vector<std::vector<double>>{{0, 1.5}, {0.25, -2e-3}, {0.5, 7}}));
  EXPECT_EQ(table.lines, (std::vector<int>{2, 4, 6}));
}

TEST(NumericTable, ReadsBlankSeparatedNumbersWithComments) {
  const NumericTable table = ParseNumericTable(
      "# x y\n1 2\t3\r\n\n  4   5 6 # the second row\n# end\n", "t.txt", Blanks());
  EXPECT_EQ(table.columns, 3u);
  EXPECT_EQ(table.rows, (std::vector<std::vector<double>>{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(table.lines, (std::vector<int>{2, 4}));
  const NumericTable empty = ParseNumericTable("# nothing\n\n", "t.txt", Blanks());
  EXPECT_EQ(empty.columns, 0u);
  EXPECT_TRUE(empty.rows.empty());
}

TEST(NumericTable, AWrongHeaderIsReportedWithWhatWasExpected) {
  EXPECT_EQ(ErrorOf("x,t\n1,2\n", Csv({"t", "x"})), "t.txt:1: header: expected 't,x', got 'x,t'");
  EXPECT_EQ(ErrorOf("", Csv({"t", "x"})), "t.txt:1: header: expected 't,x', got an empty file");
  EXPECT_EQ(ErrorOf("\n\nt\n", Csv({"t", "x"})), "t.txt:3: header: expected 't,x', got 't'");
}

TEST(NumericTable, AWrongFieldCountNamesTheLine) {
  EXPECT_EQ(ErrorOf("t,x\n1,2\n1,2,3\n", Csv({"t", "x"})),
            "t.txt:3: expected 2 fields like the header, got 3");
  EXPECT_EQ(ErrorOf("\n1 2\n3\n", Blanks()), "t.txt:3: expected 2 numbers like line 2, got 1");
  EXPECT_EQ(ErrorOf("1,2\n3,4,\n", Csv()), "t.txt:2: expected 2 numbers like line 1, got 3");
}

TEST(NumericTable, ABadNumberNamesLineColumnAndField) {
  EXPECT_EQ(ErrorOf("t,x\n0,1\n1,  abc\n", Csv({"t", "x"})),
            "t.txt:3:5: column 'x': expected a number, got 'abc'");
  EXPECT_EQ(ErrorOf("t,x\n0,\n", Csv({"t", "x"})),
            "t.txt:2:3: column 'x': expected a number, got an empty field");
  EXPECT_EQ(ErrorOf("1 2\n3\tnan\n", Blanks()),
            "t.txt:2:3: field 2: expected a finite number (no NaN or Inf), got 'nan'");
  EXPECT_EQ(ErrorOf("1e999\n", Blanks()),
            "t.txt:1:1: field 1: expected a number within the range of a double (magnitude "
            "2.2e-308 to 1.8e308 or 0), got '1e999'");
  EXPECT_EQ(ErrorOf("\"1\n", Csv()),
            "t.txt:1: malformed CSV: expected a closing '\"', got the end of the file");
}

// Random tables written with random blanks round-trip bit for bit, and a bad token put at a
// random place is reported at its line and column.
TEST(NumericTable, RandomTablesRoundTripAndBadTokensArePointedAt) {
  std::mt19937_64 random(11);
  const auto draw = [&](int n) { return static_cast<int>(random() % static_cast<unsigned>(n)); };
  for (int trial = 0; trial < 300; ++trial) {
    const bool comma = trial % 2 == 0;
    const int columns = 1 + draw(5);
    const int rows = 1 + draw(6);
    std::vector<std::vector<double>> values(rows, std::vector<double>(columns));
    const int bad_row = draw(rows);
    const int bad_column = draw(columns);
    std::string text;
    int bad_line = 0;
    size_t bad_at = 0;
    int line = 1;
    for (int r = 0; r < rows; ++r) {
      if (draw(4) == 0) {
        text += comma ? "\n" : "  \n";  // a blank line
        ++line;
      }
      std::string row_text;
      for (int c = 0; c < columns; ++c) {
        double& value = values[r][c];
        value = std::ldexp(static_cast<double>(random() >> 11), draw(200) - 150) *
                (draw(2) == 0 ? 1 : -1);
        if (c > 0) row_text += comma ? "," : " ";
        row_text += std::string(static_cast<size_t>(draw(3)), ' ');
        if (r == bad_row && c == bad_column) {
          bad_at = row_text.size() + 1;
          bad_line = line;
          row_text += "1.5x";
        } else {
          row_text += Shortest(value);
        }
        row_text += std::string(static_cast<size_t>(draw(2)), '\t');
      }
      text += row_text + "\n";
      ++line;
    }
    NumericTableFormat format = comma ? Csv() : Blanks();
    std::string good = text;
    good.replace(good.find("1.5x"), 4, Shortest(values[bad_row][bad_column]));
    const NumericTable table = ParseNumericTable(good, "t.txt", format);
    ASSERT_EQ(table.rows.size(), static_cast<size_t>(rows)) << good;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < columns; ++c) {
        ASSERT_EQ(table.rows[r][c], values[r][c]) << "row " << r << " column " << c << "\n" << good;
      }
    }
    EXPECT_EQ(ErrorOf(text, format),
              "t.txt:" + std::to_string(bad_line) + ":" + std::to_string(bad_at) + ": field " +
                  std::to_string(bad_column + 1) + ": expected a number, got '1.5x'")
        << text;
  }
}

// Whatever the bytes, the reader either reads a table or says why in a printable message.
TEST(NumericTable, RandomBytesGiveAPrintableMessage) {
  std::mt19937_64 random(3);
  for (int trial = 0; trial < 300; ++trial) {
    const std::string bytes = test::RandomBytes(random, 1 + random() % 400);
    for (const NumericTableFormat& format : {Csv({"t", "x"}), Csv(), Blanks()}) {
      const std::string message = ErrorOf(bytes, format);
      EXPECT_FALSE(test::HasControlBytes(message)) << message;
      EXPECT_LT(message.size(), 300u) << message;
    }
  }
}

}  // namespace
}  // namespace ltldmp::base
