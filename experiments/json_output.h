#pragma once
// The one JSON writer of ltldmp: what `ltldmp check --json` and `ltldmp sim --json` print, and
// the values the Python package turns into dicts (python/json_values.h), so a dict is what
// json.loads makes of the command's line. Numbers are locale-free (base/format_number.h), for
// Python's json, jq and the tests to read.
//
// Our own rather than nlohmann-json (Debian's nlohmann-json3-dev): ltldmp writes JSON and never
// reads it, a writer is 80 lines, and it spells numbers with base::FormatShortest, the same text
// as every CSV we write; a library would add a package to every machine for that.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace ltldmp::experiments {

class JsonValue;
using JsonArray = std::vector<JsonValue>;
// Members in the order they are written (an object's keys are listed once each).
using JsonObject = std::vector<std::pair<std::string, JsonValue>>;

/// null, a Boolean, an integer (signed or unsigned 64-bit, written exactly), a double (written
/// as JsonNumber: non-finite values become null), a string, an array or an object.
class JsonValue {
 public:
  using Variant = std::variant<std::nullptr_t, bool, std::int64_t, std::uint64_t, double,
                               std::string, JsonArray, JsonObject>;

  JsonValue() : value_(nullptr) {}
  JsonValue(std::nullptr_t) : value_(nullptr) {}                       // NOLINT: implicit
  JsonValue(bool value) : value_(value) {}                             // NOLINT
  JsonValue(int value) : value_(static_cast<std::int64_t>(value)) {}   // NOLINT
  JsonValue(long value) : value_(static_cast<std::int64_t>(value)) {}  // NOLINT
  JsonValue(long long value) : value_(static_cast<std::int64_t>(value)) {}  // NOLINT
  JsonValue(unsigned long value) : value_(static_cast<std::uint64_t>(value)) {}  // NOLINT
  JsonValue(unsigned long long value) : value_(static_cast<std::uint64_t>(value)) {}  // NOLINT
  JsonValue(double value) : value_(value) {}                           // NOLINT
  JsonValue(std::string value) : value_(std::move(value)) {}           // NOLINT
  JsonValue(const char* value) : value_(std::string(value)) {}         // NOLINT
  JsonValue(JsonArray value) : value_(std::move(value)) {}             // NOLINT
  JsonValue(JsonObject value) : value_(std::move(value)) {}            // NOLINT

  const Variant& variant() const { return value_; }

 private:
  Variant value_;
};

/// `value` as compact JSON text on one line (no spaces, members in their order).
std::string FormatJson(const JsonValue& value);

/// `value` as a JSON number: the shortest text that reads back as the same double
/// (base::FormatShortest: "0.1", "-2.5e-07", "5"), or null when it is not finite (JSON has no
/// NaN or Infinity).
std::string JsonNumber(double value);

/// `text` as a JSON string: between double quotes, with '"', '\\' and control characters
/// escaped (\n, \t, \r, else \u00XX). Bytes from 0x80 up pass as they are (UTF-8 stays UTF-8).
std::string JsonString(std::string_view text);

}  // namespace ltldmp::experiments
