#pragma once
// The fields of every row of a CSV text, without the line numbers base::ParseCsv adds, for
// tests that compare whole tables.

#include <string>
#include <vector>

#include "base/csv.h"

namespace ltldmp::test {

inline std::vector<std::vector<std::string>> CsvFields(const std::string& text,
                                                       const std::string& source = "test.csv") {
  std::vector<std::vector<std::string>> rows;
  for (base::CsvRow& row : base::ParseCsv(text, source)) rows.push_back(std::move(row.fields));
  return rows;
}

}  // namespace ltldmp::test
