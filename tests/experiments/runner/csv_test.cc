#include "experiments/runner/csv.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::runner {
namespace {

TEST(Csv, QuotesOnlyWhatNeedsQuotes) {
  EXPECT_EQ(FormatCsvRow({"a", "1.5", ""}), "a,1.5,\n");
  EXPECT_EQ(FormatCsvRow({"a,b", "say \"hi\"", "two\nlines", " padded"}),
            "\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\" padded\"\n");
}

TEST(Csv, RoundTripsAwkwardFields) {
  const std::vector<std::vector<std::string>> rows = {
      {"run", "failure", "empty"},
      {"task=avoid,seed=1", "exception: \"bad\" value,\nsecond line\r\n", ""},
      {"x", "", "last"}};
  std::string text;
  for (const auto& row : rows) text += FormatCsvRow(row);
  EXPECT_EQ(ParseCsv(text, "f.csv"), rows);
}

TEST(Csv, AcceptsCrLfAndAMissingFinalLineEnd) {
  const std::vector<std::vector<std::string>> expected = {{"a", "b"}, {"1", "2"}};
  EXPECT_EQ(ParseCsv("a,b\r\n1,2\r\n", "f.csv"), expected);
  EXPECT_EQ(ParseCsv("a,b\n1,2", "f.csv"), expected);
  EXPECT_TRUE(ParseCsv("", "f.csv").empty());
}

TEST(Csv, MalformedQuotesNameTheFileAndLine) {
  try {
    ParseCsv("a,b\n\"open,2\n", "runs/x.csv");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "runs/x.csv:2: malformed CSV: expected a closing '\"', got the end of the file");
  }
  try {
    ParseCsv("a,b\n\"x\"y,2\n", "runs/x.csv");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "runs/x.csv:2: malformed CSV: expected ',' or a line end after a quoted field, got "
              "'y'");
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
