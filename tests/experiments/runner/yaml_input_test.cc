#include "experiments/runner/yaml_input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <clocale>
#include <random>
#include <string>
#include <vector>

namespace ltldmp::experiments::runner {
namespace {

YamlValue Load(const std::string& text) { return LoadYamlDocument(text, "f.yaml", "test file"); }

// "<message> [<field>]" of what `read` throws, or "no error".
template <typename F>
std::string ErrorOf(F read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return std::string(e.what()) + " [" + e.field() + "]";
  }
  return "no error";
}

TEST(YamlInput, DescribeNamesWhatWasFound) {
  EXPECT_EQ(Describe(YAML::Load("abc")), "'abc'");
  EXPECT_EQ(Describe(YAML::Load("[1]")), "a list");
  EXPECT_EQ(Describe(YAML::Load("[]")), "an empty list");
  EXPECT_EQ(Describe(YAML::Load("{a: 1}")), "a map");
  EXPECT_EQ(Describe(YAML::Load("{}")), "an empty map");
  EXPECT_EQ(Describe(YAML::Node()), "nothing");
  // Control characters are escaped and long scalars cut (base::Quote).
  EXPECT_EQ(Describe(YAML::Load("\"a\\tb\"")), "'a\\tb'");
  EXPECT_EQ(Describe(YAML::Load(std::string(100, 'x'))), "'" + std::string(60, 'x') + "...'");
}

TEST(YamlInput, DocumentsAndInvalidYaml) {
  EXPECT_EQ(ErrorOf([] { Load("a: 1\n---\nb: 2\n"); }),
            "f.yaml:3:1: test file: expected one YAML document, got 2 documents []");
  EXPECT_THAT(ErrorOf([] { Load("a: [1\n"); }), ::testing::StartsWith("f.yaml:"));
  EXPECT_THAT(ErrorOf([] { Load("a: [1\n"); }), ::testing::HasSubstr(": invalid YAML: "));
  EXPECT_EQ(ErrorOf([] { YamlMap(Load(""), "a map"); }),
            "f.yaml:1:1: test file: expected a map, got an empty file []");
  EXPECT_THAT(ErrorOf([] { ReadYamlFile("/nonexistent/f.yaml", "test file"); }),
              ::testing::StartsWith("/nonexistent/f.yaml: cannot read the test file: expected a "
                                    "readable YAML file, got "));
}

TEST(YamlInput, RepeatedKeysAreErrorsAtEveryDepth) {
  EXPECT_EQ(ErrorOf([] { YamlMap(Load("a: 1\nb: 2\na: 3\n"), "a map"); }),
            "f.yaml:3:1: test file: expected each key once, got 'a' again (first at line 1, "
            "column 1) []");
  const YamlMap top(Load("outer:\n  inner: {k: 1, k: 2}\n"), "a map");
  const YamlMap outer(top.Find("outer")->value, "a map");
  EXPECT_EQ(ErrorOf([&] { YamlMap(outer.Find("inner")->value, "a map"); }),
            "f.yaml:2:17: outer.inner: expected each key once, got 'k' again (first at line 2, "
            "column 11) [outer.inner]");
  EXPECT_EQ(ErrorOf([] { YamlMap(Load("[a]: 1\n"), "a map"); }),
            "f.yaml:1:1: test file: expected a name as key, got a list []");
}

TEST(YamlInput, UnknownKeysListTheAllowedOnes) {
  const YamlMap top(Load("name: a\ncolour: red\nsub: {x: 1}\n"), "a map");
  EXPECT_EQ(ErrorOf([&] {
              top.AllowOnly({"name", "sub"});
            }),
            "f.yaml:2:1: unknown key at the top level: expected one of name, sub, got 'colour' "
            "[colour]");
  const YamlMap sub(top.Find("sub")->value, "a map");
  EXPECT_EQ(ErrorOf([&] {
              sub.AllowOnly({"y", "z"});
            }),
            "f.yaml:3:7: unknown key in sub: expected one of y, z, got 'x' [sub.x]");
  EXPECT_EQ(top.Find("missing"), nullptr);
  EXPECT_EQ(top.Find("sub")->value.place.field, "sub");
}

TEST(YamlInput, TypedScalarsWithRanges) {
  const YamlMap map(Load("n: 12\nx: 0.5\nq: \"3\"\nb: True\nl: [1, 2, 3]\nc: 1,5\ne:\n"), "a map");
  auto value = [&](const char* key) { return map.Find(key)->value; };
  EXPECT_EQ(ReadInteger(value("n"), IntegerRange{0, 100}), 12);
  EXPECT_EQ(ErrorOf([&] {
              ReadInteger(value("n"), IntegerRange{0, 10});
            }),
            "f.yaml:1:4: n: expected an integer from 0 to 10, got '12' [n]");
  EXPECT_EQ(ErrorOf([&] { ReadInteger(value("x"), IntegerRange{}); }),
            "f.yaml:2:4: x: expected an integer, got '0.5' [x]");
  EXPECT_EQ(ReadNumber(value("x"), NumberRange{0, 1}), 0.5);
  EXPECT_EQ(ErrorOf([&] {
              ReadNumber(value("x"), NumberRange{0.5, 1, true});
            }),
            "f.yaml:2:4: x: expected a number > 0.5 and <= 1, got '0.5' [x]");
  EXPECT_EQ(ErrorOf([&] { ReadNumber(value("q"), NumberRange{}); }),
            "f.yaml:3:4: q: expected a finite number, got the quoted string '3' (write numbers "
            "and true/false without quotes) [q]");
  EXPECT_EQ(ErrorOf([&] {
              ReadNumber(value("c"), NumberRange{0, 10});
            }),
            "f.yaml:6:4: c: expected a number from 0 to 10, got '1,5' [c]");
  EXPECT_EQ(ErrorOf([&] {
              ReadNumber(value("e"), NumberRange{0, 10});
            }),
            "f.yaml:7:1: e: expected a number from 0 to 10, got nothing [e]");
  EXPECT_TRUE(ReadBool(value("b")));
  EXPECT_EQ(ReadScalar(value("q"), "text"), "3");
  EXPECT_EQ(ReadNumbers(value("l"), 3, NumberRange{0, 3}), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(ErrorOf([&] { ReadNumbers(value("l"), 2, NumberRange{}); }),
            "f.yaml:5:4: l: expected a list of 2 numbers, got a list of 3 [l]");
  EXPECT_EQ(ErrorOf([&] {
              ReadNumbers(value("l"), 3, NumberRange{0, 2});
            }),
            "f.yaml:5:11: l[2]: expected a number from 0 to 2, got '3' [l[2]]");
  EXPECT_EQ(ErrorOf([&] { ReadTexts(value("n"), 1); }),
            "f.yaml:1:4: n: expected a non-empty list, got '12' [n]");
}

TEST(YamlInput, RangeDescriptions) {
  EXPECT_EQ(NumberRange{}.Describe(), "a finite number");
  EXPECT_EQ((NumberRange{0, 1e6}.Describe()), "a number from 0 to 1000000");
  EXPECT_EQ((NumberRange{0, 0.33}.Describe()), "a number from 0 to 0.33");
  EXPECT_EQ(IntegerRange{}.Describe(), "an integer");
  EXPECT_EQ((IntegerRange{1, 10000}.Describe()), "an integer from 1 to 10000");
}

// Property: every integer inside the range reads back, every one outside is refused, over
// seeded random ranges and values.
TEST(YamlInput, IntegerRangePropertyOverRandomCases) {
  std::mt19937_64 rng(7);
  constexpr int kNumTrials = 500;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const std::int64_t low = static_cast<std::int64_t>(rng() % 2000) - 1000;
    const std::int64_t high = low + static_cast<std::int64_t>(rng() % 1000);
    const std::int64_t value = static_cast<std::int64_t>(rng() % 4000) - 2000;
    const FieldAt place{SourceLocation{"f.yaml", 1, 1, ""}, "n", ""};
    const bool inside = value >= low && value <= high;
    const std::string text = std::to_string(value);
    if (inside) {
      EXPECT_EQ(ParseIntegerText(text, true, IntegerRange{low, high}, place), value);
    } else {
      EXPECT_EQ(ErrorOf([&] {
                  ParseIntegerText(text, true, IntegerRange{low, high}, place);
                }),
                "f.yaml:1:1: n: expected an integer from " + std::to_string(low) + " to " +
                    std::to_string(high) + ", got '" + text + "' [n]")
          << "trial " << trial;
    }
  }
}

TEST(YamlInput, NumbersIgnoreTheLocale) {
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous == nullptr ? "C" : previous;
  if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8") == nullptr &&
      std::setlocale(LC_NUMERIC, "de_DE") == nullptr) {
    GTEST_SKIP() << "no de_DE locale installed";
  }
  const YamlMap map(Load("x: 0.25\nc: 0,25\n"), "a map");
  const double dot = ReadNumber(map.Find("x")->value, NumberRange{});
  const std::string comma = ErrorOf([&] { ReadNumber(map.Find("c")->value, NumberRange{}); });
  std::setlocale(LC_NUMERIC, saved.c_str());
  EXPECT_EQ(dot, 0.25);
  EXPECT_EQ(comma, "f.yaml:2:4: c: expected a finite number, got '0,25' [c]");
}

enum class Shape { kDisc, kBox };
constexpr Named<Shape> kShapes[] = {{"disc", Shape::kDisc}, {"box", Shape::kBox}};

TEST(YamlInput, EnumsReadThroughOneNameTable) {
  const YamlMap map(Load("a: box\nb: cube\nc: [disc]\n"), "a map");
  EXPECT_EQ(ReadEnum(map.Find("a")->value, kShapes), Shape::kBox);
  EXPECT_EQ(ErrorOf([&] { ReadEnum(map.Find("b")->value, kShapes); }),
            "f.yaml:2:4: b: expected one of disc, box, got 'cube' [b]");
  EXPECT_EQ(ErrorOf([&] { ReadEnum(map.Find("c")->value, kShapes); }),
            "f.yaml:3:4: c: expected one of disc, box, got a list [c]");
  EXPECT_EQ(FindNamed(kShapes, "disc")->value, Shape::kDisc);
  EXPECT_EQ(FindNamed(kShapes, "Disc"), nullptr);
}

}  // namespace
}  // namespace ltldmp::experiments::runner
