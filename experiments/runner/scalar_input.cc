#include "experiments/runner/scalar_input.h"

#include <cmath>

#include "base/format_number.h"
#include "base/parse_number.h"

namespace ltldmp::experiments::runner {
namespace {

// The shortest text that reads back as `value`, whole numbers without an exponent: bounds in
// messages read as they would be written (100000, 0.01).
std::string Shortest(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return base::FormatShortest(value);
}

}  // namespace

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string LineAndColumn(const SourceLocation& location) {
  return "line " + std::to_string(location.line) + ", column " + std::to_string(location.column);
}

std::string FieldAt::Name() const {
  if (!label.empty()) return label;
  if (!field.empty()) return field;
  return "the top level";
}

void FieldAt::Reject(const std::string& expected, const std::string& got) const {
  ThrowConfigError(at, Name(), expected, got, field);
}

bool NumberRange::Contains(double value) const {
  return (exclude_minimum ? value > minimum : value >= minimum) && value <= maximum;
}

std::string NumberRange::Describe() const {
  const bool low = std::isfinite(minimum);
  const bool high = std::isfinite(maximum);
  if (!low && !high) return "a finite number";
  if (!low) return "a number <= " + Shortest(maximum);
  if (!high) return std::string("a number ") + (exclude_minimum ? "> " : ">= ") + Shortest(minimum);
  if (exclude_minimum) return "a number > " + Shortest(minimum) + " and <= " + Shortest(maximum);
  return "a number from " + Shortest(minimum) + " to " + Shortest(maximum);
}

std::string IntegerRange::Describe() const {
  constexpr std::int64_t kLowest = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kHighest = std::numeric_limits<std::int64_t>::max();
  if (minimum == kLowest && maximum == kHighest) return "an integer";
  if (maximum == kHighest) return "an integer >= " + std::to_string(minimum);
  if (minimum == kLowest) return "an integer <= " + std::to_string(maximum);
  return "an integer from " + std::to_string(minimum) + " to " + std::to_string(maximum);
}

std::string DescribeScalar(std::string_view text, bool plain) {
  if (plain) return Quote(text);
  return "the quoted string " + Quote(text) + " (write numbers and true/false without quotes)";
}

double ParseNumberText(std::string_view text, bool plain, const NumberRange& range,
                       const FieldAt& place) {
  double value = 0;
  if (!plain || !base::ParseFiniteNumber(text, &value).empty() || !range.Contains(value)) {
    place.Reject(range.Describe(), DescribeScalar(text, plain));
  }
  return value;
}

std::int64_t ParseIntegerText(std::string_view text, bool plain, const IntegerRange& range,
                              const FieldAt& place) {
  std::int64_t value = 0;
  if (!plain || !base::ParseInteger(text, range.minimum, range.maximum, &value).empty()) {
    place.Reject(range.Describe(), DescribeScalar(text, plain));
  }
  return value;
}

bool ParseBoolText(std::string_view text, bool plain, const FieldAt& place) {
  if (plain && (text == "true" || text == "True" || text == "TRUE")) return true;
  if (plain && (text == "false" || text == "False" || text == "FALSE")) return false;
  place.Reject("true or false", DescribeScalar(text, plain));
}

}  // namespace ltldmp::experiments::runner
