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
              HasSubstr("f.yaml:1:11: formats[0]: expected one of png, svg, pdf, got 'gif'"));
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e, seed: -1}\n"),
              HasSubstr("f.yaml:2:52: figures[0].seed: expected an integer from 0 to 1000000000, "
                        "got '-1'"));
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e, seed: 1e12}\n"),
              HasSubstr("figures[0].seed: expected an integer from 0 to 1000000000, got '1e12'"));
  EXPECT_THAT(
      ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e, seed: 99999999999}\n"),
              HasSubstr("got '99999999999'"));
  EXPECT_THAT(
      ErrorOf("figures:\n  - {name: a, type: elaboration, experiment: e, draw: [avoid:o7:1]}\n"),
      HasSubstr("f.yaml:2:56: figures[0].draw[0]: expected avoid:<object>:<radius>"));
  EXPECT_THAT(
      ErrorOf("figures:\n  - {name: a, type: elaboration, experiment: e, "
              "draw: [\"avoid:o1:0,1\"]}\n"),
      HasSubstr("figures[0].draw[0]: expected avoid:<object>:<radius>"));
}

TEST(ParseFiguresConfig, MissingKeysATypeNeedsAreNamed) {
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: loss_curve, experiment: e, modes: [x]}\n"),
              HasSubstr("f.yaml:2:5: figures[0]: expected a 'task' key, got none"));
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: spill_chart, experiment: e}\n"),
              HasSubstr("expected a 'modes' key"));
  EXPECT_THAT(ErrorOf("figures:\n  - {type: one_shot, experiment: e}\n"),
              HasSubstr("expected a 'name' key"));
  EXPECT_EQ(ErrorOf("name: x\n"),
            "f.yaml:1:1: figures file: expected a 'figures' key, got none");
}

TEST(ParseFiguresConfig, DuplicateNamesAndMalformedYamlAreErrors) {
  EXPECT_THAT(ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e}\n"
                      "  - {name: a, type: one_shot, experiment: e}\n"),
              HasSubstr("f.yaml:3:5: figures[1].name: expected unique names, got 'a' again "
                        "(first at line 2, column 5)"));
  EXPECT_THAT(ErrorOf("figures: [\n"), HasSubstr("f.yaml:"));
}

TEST(ParseFiguresConfig, RepeatedKeysAreErrorsAtEveryLevel) {
  // The top level too: yaml-cpp would silently keep one of the two.
  EXPECT_EQ(ErrorOf("name: a\nname: b\nfigures:\n  - {name: a, type: one_shot, experiment: e}\n"),
            "f.yaml:2:1: figures file: expected each key once, got 'name' again (first at line "
            "1, column 1)");
  EXPECT_EQ(ErrorOf("figures:\n  - {name: a, type: one_shot, experiment: e, seed: 1, seed: 2}\n"),
            "f.yaml:2:55: figures[0]: expected each key once, got 'seed' again (first at line "
            "2, column 46)");
}

TEST(ParseFiguresConfig, ErrorsCarryTheFieldPath) {
  try {
    ParseFiguresConfig("figures:\n  - {name: a, type: pie, experiment: e}\n", "f.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "figures[0].type");
    EXPECT_EQ(std::string(e.what()),
              "f.yaml:2:21: figures[0].type: expected one of one_shot, elaboration, loss_curve, "
              "pose_dimensions, spill_chart, got 'pie'");
  }
}

TEST(ParseFiguresConfig, TheCommittedFiguresFilesLoad) {
  const FiguresConfig paper = LoadFiguresConfig(LTLDMP_PAPER_DIR "/figures.yaml");
  EXPECT_EQ(paper.name, "paper_figures");
  EXPECT_EQ(paper.figures.size(), 5u);
  const FiguresConfig pour =
      LoadFiguresConfig(LTLDMP_EXPERIMENTS_DIR "/robot/quick_pour_figures.yaml");
  EXPECT_EQ(pour.figures.size(), 2u);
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
  EXPECT_FALSE(ParseDrawItem("avoid:o1:0,1"));
  EXPECT_FALSE(ParseDrawItem("avoid:o1:inf"));
}

TEST(LoadFiguresConfig, MissingFileNamesThePath) {
  EXPECT_THAT([] { LoadFiguresConfig("/nonexistent/figures.yaml"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("/nonexistent/figures.yaml")));
}

}  // namespace
}  // namespace ltldmp::experiments::figures
