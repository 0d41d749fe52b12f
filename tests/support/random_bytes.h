#pragma once
// Binary garbage for the tests that give a reader a file that is not text (a binary file passed
// as a trace, a trajectory, a demonstration), and the check that the message it answers with
// is safe to print.

#include <cstddef>
#include <random>
#include <string>

namespace ltldmp::test {

// `size` (>= 1) bytes drawn uniformly from 0x00..0xFF, with at least one NUL and one 0xFF.
inline std::string RandomBytes(std::mt19937_64& random, std::size_t size) {
  std::string bytes(size, '\0');
  for (char& c : bytes) c = static_cast<char>(random() & 0xFF);
  bytes[random() % size] = '\0';
  bytes[random() % size] = '\xFF';
  return bytes;
}

// Whether `text` holds a byte a terminal would interpret: a control character (line breaks
// included: a message is one line) or DEL.
inline bool HasControlBytes(const std::string& text) {
  for (const char c : text) {
    const unsigned char byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7F) return true;
  }
  return false;
}

}  // namespace ltldmp::test
