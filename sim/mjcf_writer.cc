#include "sim/mjcf_writer.h"

#include <stdexcept>

#include "base/format_number.h"
#include "base/input_error.h"

namespace ltldmp::sim {

std::string MjcfNumber(double value, int digits) {
  if (digits < 1 || digits > kExactDigits) {
    throw base::InputError("MjcfNumber: expected 1..17 significant digits, got " +
                           std::to_string(digits));
  }
  return base::FormatSignificant(value, digits);
}

std::string EscapeMjcfAttribute(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

MjcfElement::MjcfElement(std::string tag, int digits) : tag_(std::move(tag)), digits_(digits) {
  MjcfNumber(0.0, digits_);  // rejects a bad digit count now, not at the first number
}

MjcfElement& MjcfElement::Set(std::string_view name, std::string_view text) {
  attributes_.emplace_back(std::string(name), EscapeMjcfAttribute(text));
  return *this;
}

MjcfElement& MjcfElement::Set(std::string_view name, const char* text) {
  return Set(name, std::string_view(text));
}

MjcfElement& MjcfElement::Set(std::string_view name, double value) {
  attributes_.emplace_back(std::string(name), MjcfNumber(value, digits_));
  return *this;
}

MjcfElement& MjcfElement::Set(std::string_view name, int value) {
  attributes_.emplace_back(std::string(name), std::to_string(value));
  return *this;
}

MjcfElement& MjcfElement::Set(std::string_view name, std::initializer_list<double> values) {
  std::string text;
  for (const double v : values) {
    if (!text.empty()) text += ' ';
    text += MjcfNumber(v, digits_);
  }
  attributes_.emplace_back(std::string(name), std::move(text));
  return *this;
}

MjcfElement& MjcfElement::Set(std::string_view name, const Eigen::Vector3d& value) {
  return Set(name, {value.x(), value.y(), value.z()});
}

MjcfElement& MjcfElement::Set(std::string_view name, const Eigen::Quaterniond& value) {
  return Set(name, {value.w(), value.x(), value.y(), value.z()});
}

MjcfElement& MjcfElement::Add(MjcfElement child) {
  children_.push_back(std::move(child));
  return *this;
}

MjcfElement& MjcfElement::AddRaw(std::string mjcf) {
  MjcfElement raw("", digits_);
  raw.raw_ = std::move(mjcf);
  children_.push_back(std::move(raw));
  return *this;
}

void MjcfElement::AppendTo(std::string& out, int indent_step, int depth) const {
  if (tag_.empty()) {
    out += raw_;
    return;
  }
  const std::string pad(static_cast<size_t>(indent_step * depth), ' ');
  out += pad;
  out += '<';
  out += tag_;
  for (const auto& [name, value] : attributes_) {
    out += ' ';
    out += name;
    out += "=\"";
    out += value;
    out += '"';
  }
  if (children_.empty()) {
    out += "/>\n";
    return;
  }
  out += ">\n";
  for (const MjcfElement& child : children_) child.AppendTo(out, indent_step, depth + 1);
  out += pad;
  out += "</";
  out += tag_;
  out += ">\n";
}

std::string MjcfElement::Text(int indent_step) const {
  std::string out;
  AppendTo(out, indent_step, 0);
  return out;
}

std::string MjcfText(const std::vector<MjcfElement>& elements, int indent_step) {
  std::string out;
  for (const MjcfElement& e : elements) e.AppendTo(out, indent_step, 0);
  return out;
}

}  // namespace ltldmp::sim
