#include "base/quote.h"

#include <algorithm>
#include <cstdio>

namespace ltldmp::base {
namespace {

// Length of the well-formed UTF-8 sequence starting at text[i] (2 to 4 bytes, no overlong
// forms, no surrogates, at most U+10FFFF), or 0 if there is none.
std::size_t Utf8SequenceLength(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

// Appends the display form of the character at text[i] to `out`; returns its length in bytes.
std::size_t AppendEscaped(std::string_view text, std::size_t i, std::string* out) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  if (c >= 0x20 && c < 0x7F) {
    out->push_back(static_cast<char>(c));
    return 1;
  }
  if (c == '\n') {
    *out += "\\n";
    return 1;
  }
  if (c == '\r') {
    *out += "\\r";
    return 1;
  }
  if (c == '\t') {
    *out += "\\t";
    return 1;
  }
  if (const std::size_t length = Utf8SequenceLength(text, i); length > 0) {
    out->append(text.substr(i, length));
    return length;
  }
  char escaped[8];
  std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
  *out += escaped;
  return 1;
}

// Escapes text[begin, end); a UTF-8 sequence that starts before `end` is kept whole.
std::string EscapeRange(std::string_view text, std::size_t begin, std::size_t end) {
  std::string out;
  for (std::size_t i = begin; i < end;) i += AppendEscaped(text, i, &out);
  return out;
}

// Moves `i` back to the start of the UTF-8 sequence it is inside (at most 3 bytes back).
std::size_t CharacterStart(std::string_view text, std::size_t i) {
  for (int back = 0; back < 3 && i > 0 && i < text.size(); ++back) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c & 0xC0) != 0x80) break;
    --i;
  }
  return i;
}

}  // namespace

std::string Escape(std::string_view text) { return EscapeRange(text, 0, text.size()); }

std::string Quote(std::string_view text, std::size_t max_shown) {
  if (text.size() <= max_shown) return "'" + Escape(text) + "'";
  const std::size_t cut = CharacterStart(text, max_shown);
  return "'" + EscapeRange(text, 0, cut) + "...'";
}

Excerpt ExcerptAround(std::string_view line, std::size_t position, std::size_t width) {
  position = std::min(position, line.size());
  width = std::max<std::size_t>(width, 8);
  std::size_t begin = 0;
  std::size_t end = line.size();
  if (line.size() > width) {
    // Two thirds of the window before the position: what led to an error matters most.
    const std::size_t before = width * 2 / 3;
    begin = position > before ? position - before : 0;
    end = std::min(line.size(), begin + width);
    if (end - begin < width) begin = end > width ? end - width : 0;
    begin = CharacterStart(line, begin);
  }
  Excerpt excerpt;
  if (begin > 0) excerpt.text = "...";
  excerpt.caret = excerpt.text.size() + EscapeRange(line, begin, position).size();
  excerpt.text += EscapeRange(line, begin, end);
  if (end < line.size()) excerpt.text += "...";
  return excerpt;
}

}  // namespace ltldmp::base
