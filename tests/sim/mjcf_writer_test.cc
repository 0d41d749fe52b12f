#include "sim/mjcf_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>

#include "base/input_error.h"
#include "sim/mujoco_model.h"

namespace ltldmp::sim {
namespace {

constexpr int kNumTrials = 100000;

std::uint64_t Bits(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof v);
  return bits;
}

// Finite doubles of every magnitude and sign: random bit patterns, non-finite ones skipped.
double RandomFinite(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double v = 0;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) return v;
  }
}

TEST(MjcfNumber, ExactDigitsParseBackToTheSameBits) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> metres(-3.0, 3.0);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    // Half arbitrary bit patterns (subnormals, huge, tiny), half numbers like a model's.
    const double v = trial % 2 == 0 ? RandomFinite(rng) : metres(rng);
    const std::string text = MjcfNumber(v);
    EXPECT_EQ(Bits(std::strtod(text.c_str(), nullptr)), Bits(v)) << text;
  }
  for (const double v : {0.0, -0.0, 1e-308, 5e-324, 1.7976931348623157e308}) {
    EXPECT_EQ(Bits(std::strtod(MjcfNumber(v).c_str(), nullptr)), Bits(v)) << MjcfNumber(v);
  }
}

TEST(MjcfNumber, IsPrintfsGWithTheSameDigits) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> metres(-3.0, 3.0);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const double v = trial % 2 == 0 ? RandomFinite(rng) : metres(rng);
    const int digits = 1 + trial % 17;
    char expected[64];
    std::snprintf(expected, sizeof expected, "%.*g", digits, v);
    EXPECT_EQ(MjcfNumber(v, digits), expected) << "digits " << digits;
  }
}

TEST(MjcfNumber, WritesTheDigitsAskedFor) {
  EXPECT_EQ(MjcfNumber(0.1), "0.10000000000000001");
  EXPECT_EQ(MjcfNumber(1.0 / 3, kSceneDigits), "0.333333333333");
  EXPECT_EQ(MjcfNumber(0.002, kSceneDigits), "0.002");
  EXPECT_EQ(MjcfNumber(-0.0), "-0");
  EXPECT_EQ(MjcfNumber(1e-9), "1.0000000000000001e-09");
  EXPECT_EQ(MjcfNumber(200000), "200000");
}

TEST(MjcfNumber, RejectsADigitCountOutside1To17) {
  EXPECT_THAT([] { MjcfNumber(1.0, 0); },
              ::testing::ThrowsMessage<base::InputError>(
                  "MjcfNumber: expected 1..17 significant digits, got 0"));
  EXPECT_THAT([] { MjcfElement("geom", 18); },
              ::testing::ThrowsMessage<base::InputError>(
                  "MjcfNumber: expected 1..17 significant digits, got 18"));
}

TEST(EscapeMjcfAttribute, EscapesTheFiveXmlSpecials) {
  EXPECT_EQ(EscapeMjcfAttribute("plain name_1"), "plain name_1");
  EXPECT_EQ(EscapeMjcfAttribute("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e&apos;f");
  EXPECT_EQ(EscapeMjcfAttribute("&amp;"), "&amp;amp;");
  EXPECT_EQ(EscapeMjcfAttribute(""), "");
}

TEST(EscapeMjcfAttribute, MujocoReadsBackTheOriginalText) {
  const std::string name = "cup \"A\" & <B>'s";
  MjcfElement body("body");
  body.Set("name", name).Add(MjcfElement("geom").Set("type", "sphere").Set("size", 0.1));
  const std::string doc =
      MjcfElement("mujoco").Add(MjcfElement("worldbody").Add(std::move(body))).Text(2);
  const MjModelPtr model = LoadMjcfString(doc, "escape test");
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_BODY, name.c_str()), 0) << doc;
}

TEST(MjcfElement, WritesAttributesInOrderAndNestsWithTheIndentation) {
  MjcfElement body("body", kSceneDigits);
  body.Set("name", "ball_0")
      .Set("pos", Eigen::Vector3d(1.0 / 3, 0, -2))
      .Set("quat", Eigen::Quaterniond(1, 0, 0, 0))
      .Set("n", 7)
      .Set("size", {0.5, 0.25})
      .Add(MjcfElement("freejoint"))
      .AddRaw("<site name=\"raw\"/>\n")
      .Add(MjcfElement("geom").Set("type", "sphere"));
  EXPECT_EQ(body.Text(2),
            "<body name=\"ball_0\" pos=\"0.333333333333 0 -2\" quat=\"1 0 0 0\" n=\"7\" "
            "size=\"0.5 0.25\">\n"
            "  <freejoint/>\n"
            "<site name=\"raw\"/>\n"
            "  <geom type=\"sphere\"/>\n"
            "</body>\n");
  EXPECT_EQ(MjcfElement("outer").Add(MjcfElement("inner").Add(MjcfElement("leaf"))).Text(0),
            "<outer>\n<inner>\n<leaf/>\n</inner>\n</outer>\n");
  EXPECT_EQ(MjcfText({MjcfElement("a"), MjcfElement("b").Set("x", 1.5)}), "<a/>\n<b x=\"1.5\"/>\n");
}

}  // namespace
}  // namespace ltldmp::sim
