#include "experiments/json_output.h"

#include <cmath>

#include "base/format_number.h"

namespace ltldmp::experiments {

namespace {

void AppendJson(const JsonValue& value, std::string* out) {
  struct Append {
    std::string* out;
    void operator()(std::nullptr_t) const { *out += "null"; }
    void operator()(bool v) const { *out += v ? "true" : "false"; }
    void operator()(std::int64_t v) const { *out += std::to_string(v); }
    void operator()(std::uint64_t v) const { *out += std::to_string(v); }
    void operator()(double v) const { *out += JsonNumber(v); }
    void operator()(const std::string& v) const { *out += JsonString(v); }
    void operator()(const JsonArray& array) const {
      *out += '[';
      for (size_t i = 0; i < array.size(); ++i) {
        if (i > 0) *out += ',';
        AppendJson(array[i], out);
      }
      *out += ']';
    }
    void operator()(const JsonObject& object) const {
      *out += '{';
      for (size_t i = 0; i < object.size(); ++i) {
        if (i > 0) *out += ',';
        *out += JsonString(object[i].first);
        *out += ':';
        AppendJson(object[i].second, out);
      }
      *out += '}';
    }
  };
  std::visit(Append{out}, value.variant());
}

}  // namespace

std::string FormatJson(const JsonValue& value) {
  std::string out;
  AppendJson(value, &out);
  return out;
}

std::string JsonNumber(double value) {
  return std::isfinite(value) ? base::FormatShortest(value) : "null";
}

std::string JsonString(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string quoted = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        quoted += "\\\"";
        break;
      case '\\':
        quoted += "\\\\";
        break;
      case '\n':
        quoted += "\\n";
        break;
      case '\t':
        quoted += "\\t";
        break;
      case '\r':
        quoted += "\\r";
        break;
      default: {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20) {
          quoted += "\\u00";
          quoted += kHex[byte >> 4];
          quoted += kHex[byte & 0xf];
        } else {
          quoted += c;
        }
      }
    }
  }
  return quoted + "\"";
}

}  // namespace ltldmp::experiments
