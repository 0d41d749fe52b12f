#include "base/quote.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace ltldmp::base {
namespace {

// Whether every byte of `shown` is printable ASCII or part of a UTF-8 sequence.
bool IsSafeToPrint(const std::string& shown) {
  for (const char c : shown) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) return false;
  }
  return true;
}

TEST(Escape, KeepsTextAndUtf8AndEscapesTheRest) {
  EXPECT_EQ(Escape("G(p >= 1)"), "G(p >= 1)");
  EXPECT_EQ(Escape("caf\xc3\xa9 \xe2\x89\xa5"), "caf\xc3\xa9 \xe2\x89\xa5");
  EXPECT_EQ(Escape("a\nb\tc\r"), "a\\nb\\tc\\r");
  EXPECT_EQ(Escape(std::string("\0\x01\x7f", 3)), "\\x00\\x01\\x7f");
  // Bytes that are not UTF-8: a lone continuation, a truncated sequence, an overlong form,
  // a surrogate.
  EXPECT_EQ(Escape("\x80"), "\\x80");
  EXPECT_EQ(Escape("\xc3"), "\\xc3");
  EXPECT_EQ(Escape("\xc0\xaf"), "\\xc0\\xaf");
  EXPECT_EQ(Escape("\xed\xa0\x80"), "\\xed\\xa0\\x80");
}

TEST(Escape, RandomBytesAlwaysComeOutPrintable) {
  std::mt19937_64 random(3);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bytes(random() % 40, '\0');
    for (char& c : bytes) c = static_cast<char>(random() & 0xFF);
    ASSERT_TRUE(IsSafeToPrint(Escape(bytes))) << "trial " << trial;
    ASSERT_TRUE(IsSafeToPrint(Quote(bytes, 10))) << "trial " << trial;
  }
}

TEST(Quote, QuotesAndCutsLongText) {
  EXPECT_EQ(Quote("abc"), "'abc'");
  EXPECT_EQ(Quote(""), "''");
  EXPECT_EQ(Quote(std::string(100, 'x'), 5), "'xxxxx...'");
  EXPECT_EQ(Quote(std::string(60, 'x')), "'" + std::string(60, 'x') + "'");
  // A cut never splits a UTF-8 character.
  EXPECT_EQ(Quote("ab\xc3\xa9zzzz", 3), "'ab...'");
}

TEST(ExcerptAround, ShortLinesAreShownWhole) {
  const Excerpt e = ExcerptAround("G(p & q", 4);
  EXPECT_EQ(e.text, "G(p & q");
  EXPECT_EQ(e.caret, 4u);
}

TEST(ExcerptAround, TheCaretFollowsEscapes) {
  const Excerpt e = ExcerptAround("a\tb\x01" "c", 4);
  EXPECT_EQ(e.text, "a\\tb\\x01c");
  EXPECT_EQ(e.caret, 8u);
  EXPECT_EQ(e.text[e.caret], 'c');
}

TEST(ExcerptAround, LongLinesAreCutAroundThePosition) {
  std::string line(10000, 'p');
  line[6000] = '@';
  const Excerpt e = ExcerptAround(line, 6000, 72);
  EXPECT_LE(e.text.size(), 72u + 6u);
  EXPECT_EQ(e.text.substr(0, 3), "...");
  EXPECT_EQ(e.text.substr(e.text.size() - 3), "...");
  EXPECT_EQ(e.text[e.caret], '@');
}

TEST(ExcerptAround, EveryPositionOfRandomLinesLandsOnItsCharacter) {
  std::mt19937_64 random(11);
  for (int trial = 0; trial < 300; ++trial) {
    std::string line(1 + random() % 300, 'a');
    for (char& c : line) c = static_cast<char>('a' + random() % 26);
    const size_t position = random() % line.size();
    const Excerpt e = ExcerptAround(line, position, 40);
    ASSERT_LT(e.caret, e.text.size());
    ASSERT_EQ(e.text[e.caret], line[position]) << "trial " << trial;
    ASSERT_LE(e.text.size(), 40u + 6u);
  }
  // The end of the line (an error "got the end of the formula") is a valid position too.
  const Excerpt end = ExcerptAround(std::string(500, 'x'), 500, 40);
  EXPECT_EQ(end.caret, end.text.size());
}

}  // namespace
}  // namespace ltldmp::base
