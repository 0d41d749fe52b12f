#include "experiments/figures/figures_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/runner/config_error.h"
#include "tests/support/error_message.h"

namespace ltldmp::experiments::figures {
namespace {

using ::testing::HasSubstr;
using runner::ConfigError;

constexpr char kGood[] = R"(name: paper
formats: [png, pdf]
figures:
  - name: fig3
    type: one_shot
    experiment: figures/fig3.yaml
    seed: 2
  - name: fig6
    type: loss_curve
    experiment: figures/fig6.yaml
    task: avoid
    modes: [train, adversarial]
  - name: fig5
    type: elaboration
    experiment: figures/fig5.yaml
    draw: ["avoid:o1:0.1", "patrol:o2", "steady:0.25:0.75"]
)";

TEST(ParseFiguresConfig, ReadsEveryFigureAndResolvesExperimentsAgainstTheFilesFolder) {
  const FiguresConfig config = ParseFiguresConfig(kGood, "/data/exp/figures.yaml");
  EXPECT_EQ(config.name, "paper");
  EXPECT_EQ(config.formats, (std::vector<std::string>{"png", "pdf"}));
  ASSERT_EQ(config.figures.size(), 3u);
  EXPECT_EQ(config.figures[0].type, FigureType::kOneShot);
  EXPECT_EQ(config.figures[0].seed, 2);
  EXPECT_EQ(config.figures[0].experiment, std::filesystem::path("/data/exp/figures/fig3.yaml"));
  EXPECT_EQ(config.figures[1].modes, (std::vector<std::string>{"train", "adversarial"}));
  EXPECT_EQ(config.figures[2].draw.size(), 3u);
}

std::string ErrorOf(const std::string& text) {
  return ::ltldmp::test::ThrowMessage<ConfigError>([&] { ParseFiguresConfig(text, "f.yaml"); });
}

TEST(ParseFiguresConfig, UnknownKeyNamesTheLineAndColumn) {
  const std::string error = ErrorOf(
      "figures:\n  - name: a\n    type: one_shot\n    experiment: e.yaml\n    colour: red\n");
  EXPECT_THAT(error, HasSubstr("f.yaml:5:5"));
  EXPECT_THAT(error, HasSubstr("'colour'"));
}

TEST(ParseFiguresConfig, BadValuesAreErrorsWithWhatWasExpected) {
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: pie, experiment: e.yaml}\n"),
              HasSubstr("expected one of one_shot, elaboration"));
  EXPECT_THAT(ErrorOf("formats: [gif]\nfigures:\n  - {name: a, type: one_shot, experiment: e}\n"),
              HasSubstr("f.yaml:1:10: formats entry: expected png, svg or pdf, got 'gif'"));
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e, seed: -1}\n"),
              HasSubstr("seed: expected an integer >= 0"));
  EXPECT_THAT(
      ErrorOf("figures:\n  - {name: a, type: elaboration, experiment: e, draw: [avoid:o7:1]}\n"),
      HasSubstr("draw entry: expected avoid:<object>:<radius>"));
}

TEST(ParseFiguresConfig, MissingKeysATypeNeedsAreNamed) {
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: loss_curve, experiment: e, modes: [x]}\n"),
              HasSubstr("figure key 'task': expected present"));
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: spill_chart, experiment: e}\n"),
              HasSubstr("figure key 'modes'"));
  EXPECT_THAT(ErrorOf("figures:\n  - {type: one_shot, experiment: e}\n"),
              HasSubstr("figure key 'name'"));
  EXPECT_THAT(ErrorOf("name: x\n"), HasSubstr("key 'figures': expected present"));
}

TEST(ParseFiguresConfig, DuplicateNamesAndMalformedYamlAreErrors) {
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e}\n"
                      "  - {name: a, type: one_shot, experiment: e}\n"),
              HasSubstr("f.yaml:3:5: figure name: expected unique names, got 'a'"));
  EXPECT_THAT(ErrorOf("figures: [\n"), HasSubstr("f.yaml:"));
}

TEST(ParseDrawItem, ParsesTheThreeShapes) {
  const auto avoid = ParseDrawItem("avoid:o2:0.25");
  ASSERT_TRUE(avoid);
  EXPECT_EQ(avoid->kind, DrawItem::kAvoid);
  EXPECT_EQ(avoid->object, "o2");
  EXPECT_EQ(avoid->a, 0.25);
  const auto band = ParseDrawItem("steady:0.2:0.8");
  ASSERT_TRUE(band);
  EXPECT_EQ(band->b, 0.8);
  EXPECT_FALSE(ParseDrawItem("steady:0.8:0.2"));
  EXPECT_FALSE(ParseDrawItem("avoid:o1:-1"));
  EXPECT_FALSE(ParseDrawItem("patrol"));
}

TEST(LoadFiguresConfig, MissingFileNamesThePath) {
  EXPECT_THAT([] { LoadFiguresConfig("/nonexistent/figures.yaml"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("/nonexistent/figures.yaml")));
}

}  // namespace
}  // namespace ltldmp::experiments::figures
