#include "base/csv.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::base {
namespace {

std::vector<std::vector<std::string>> Fields(const std::vector<CsvRow>& rows) {
  std::vector<std::vector<std::string>> fields;
  for (const CsvRow& row : rows) fields.push_back(row.fields);
  return fields;
}

TEST(Csv, QuotesOnlyWhatNeedsQuotes) {
  EXPECT_EQ(FormatCsvRow({"a", "1.5", ""}), "a,1.5,\n");
  EXPECT_EQ(FormatCsvRow({"a,b", "say \"hi\"", "two\nlines", " padded", "tab\t"}),
            "\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\" padded\",\"tab\t\"\n");
}

TEST(Csv, RoundTripsAwkwardFields) {
  const std::vector<std::vector<std::string>> rows = {
      {"run", "failure", "empty"},
      {"task=avoid,seed=1", "exception: \"bad\" value,\nsecond line\r\n", ""},
      {"x", "", "last"}};
  std::string text;
  for (const auto& row : rows) text += FormatCsvRow(row);
  EXPECT_EQ(Fields(ParseCsv(text, "f.csv")), rows);
}

// Random rows of random bytes drawn from the characters that matter to CSV round-trip.
TEST(Csv, RoundTripsRandomRows) {
  const std::string alphabet = "ab ,\"\n\r\t;x\xc3\xa9";
  std::mt19937_64 random(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::vector<std::string>> rows(1 + random() % 4);
    const size_t width = 1 + random() % 4;
    std::string text;
    for (auto& row : rows) {
      row.resize(width);
      for (auto& field : row) {
        const size_t length = random() % 6;
        for (size_t k = 0; k < length; ++k) field += alphabet[random() % alphabet.size()];
      }
      // A lone empty field is written as an empty line, which reads back as one empty field.
      text += FormatCsvRow(row);
    }
    ASSERT_EQ(Fields(ParseCsv(text, "random.csv")), rows) << "trial " << trial << ": " << text;
  }
}

TEST(Csv, AcceptsCrLfAByteOrderMarkAndAMissingFinalLineEnd) {
  const std::vector<std::vector<std::string>> expected = {{"a", "b"}, {"1", "2"}};
  EXPECT_EQ(Fields(ParseCsv("a,b\r\n1,2\r\n", "f.csv")), expected);
  EXPECT_EQ(Fields(ParseCsv("a,b\n1,2", "f.csv")), expected);
  EXPECT_EQ(Fields(ParseCsv("\xEF\xBB\xBF" "a,b\n1,2\n", "f.csv")), expected);
  EXPECT_TRUE(ParseCsv("", "f.csv").empty());
}

TEST(Csv, RowsKnowTheLineTheyStartOn) {
  const std::vector<CsvRow> rows = ParseCsv("a,b\n\"two\nlines\",x\n\nlast,1\n", "f.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].line, 1);
  EXPECT_EQ(rows[1].line, 2);
  EXPECT_EQ(rows[2].line, 4);
  EXPECT_EQ(rows[2].fields, std::vector<std::string>{""}) << "a blank line is one empty field";
  EXPECT_EQ(rows[3].line, 5);
}

TEST(Csv, MalformedQuotesNameTheFileAndLine) {
  try {
    ParseCsv("a,b\n\"open,2\n", "runs/x.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "runs/x.csv:2: malformed CSV: expected a closing '\"', got the end of the file");
  }
  try {
    ParseCsv("a,b\n\"x\"\x01y,2\n", "runs/x.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "runs/x.csv:2: malformed CSV: expected ',' or a line end after a quoted field, got "
              "'\\x01'");
  }
}

}  // namespace
}  // namespace ltldmp::base
