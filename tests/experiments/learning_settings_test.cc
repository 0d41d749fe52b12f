#include "experiments/learning_settings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "experiments/robot/robot_kind.h"
#include "experiments/runner/config.h"
#include "experiments/runner/demo_kind.h"
#include "experiments/runner/grid.h"
#include "experiments/two_d/two_d_kind.h"

namespace ltldmp::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<runner::ExperimentKind>& Kinds() {
  static const std::vector<runner::ExperimentKind> kinds = {TwoDKind(), robot::RobotKind(),
                                                            runner::DemoKind()};
  return kinds;
}

// "<message> [<field>]" of expanding (and so validating) the experiment `yaml`, or "no error".
std::string ErrorOf(const std::string& yaml) {
  try {
    runner::ExpandGrid(runner::ParseExperimentConfig(yaml, "exp.yaml", Kinds()));
  } catch (const runner::ConfigError& e) {
    return std::string(e.what()) + " [" + e.field() + "]";
  }
  return "no error";
}

std::string TwoD(const std::string& setting) {
  return "name: x\nkind: two_d\nsettings:\n  " + setting + "\n";
}
std::string Robot(const std::string& setting) {
  return "name: x\nkind: robot\nsettings:\n  " + setting + "\n";
}

TEST(LearningSettings, EveryCommittedExperimentFileLoadsAndValidates) {
  for (const char* file :
       {"paper/quick_one_shot.yaml", "paper/table1_one_shot.yaml",
        "paper/table1_one_shot_authors.yaml", "paper/table2_generalized.yaml",
        "paper/figures/fig3_one_shot.yaml", "paper/figures/fig5_elaboration.yaml",
        "paper/figures/fig6_avoid_loss.yaml", "paper/figures/robot_pour.yaml",
        "robot/camera_inputs.yaml", "robot/pour_generalized.yaml", "robot/quick_pour.yaml",
        "robot/table3_robot.yaml", "runner/examples/demo.yaml"}) {
    SCOPED_TRACE(file);
    const runner::ExperimentConfig config =
        runner::LoadExperimentConfig(std::string(LTLDMP_EXPERIMENTS_DIR "/") + file, Kinds());
    EXPECT_FALSE(runner::ExpandGrid(config).empty());
  }
}

TEST(LearningSettings, TheDefaultsPass) {
  EXPECT_EQ(ErrorOf("name: x\nkind: two_d\n"), "no error");
  EXPECT_EQ(ErrorOf("name: x\nkind: robot\n"), "no error");
}

TEST(LearningSettings, NumbersBeyondTheirMaximumAreRefusedWithTheRange) {
  EXPECT_EQ(ErrorOf(TwoD("epochs: 99999999999999")),
            "exp.yaml:4:11: setting 'epochs': expected an integer from 1 to 10000, got "
            "'99999999999999' (in run single) [settings.epochs]");
  EXPECT_EQ(ErrorOf(TwoD("epochs: 0")),
            "exp.yaml:4:11: setting 'epochs': expected an integer from 1 to 10000, got '0' (in "
            "run single) [settings.epochs]");
  EXPECT_THAT(ErrorOf(TwoD("batch_size: 100000")),
              HasSubstr("expected an integer from 1 to 1000, got '100000'"));
  EXPECT_THAT(ErrorOf(TwoD("iterations: 5000")),
              HasSubstr("expected an integer from 1 to 1000, got '5000'"));
  EXPECT_THAT(ErrorOf(TwoD("basis: 1")), HasSubstr("expected an integer from 2 to 1000, got '1'"));
  EXPECT_THAT(ErrorOf(TwoD("log_every: 20000")),
              HasSubstr("expected an integer from 1 to 10000, got '20000'"));
  EXPECT_THAT(ErrorOf(TwoD("refine_iterations: 1000000")),
              HasSubstr("expected an integer from 1 to 10000, got '1000000'"));
  EXPECT_EQ(ErrorOf(TwoD("learning_rate: 10")),
            "exp.yaml:4:18: setting 'learning_rate': expected a number > 0 and <= 1, got '10' "
            "(in run single) [settings.learning_rate]");
  EXPECT_THAT(ErrorOf(TwoD("learning_rate: 0")), HasSubstr("expected a number > 0 and <= 1"));
  EXPECT_THAT(ErrorOf(TwoD("eta: 1000")), HasSubstr("expected a number from 0 to 100, got '1000'"));
  EXPECT_THAT(ErrorOf(TwoD("gamma: 5")), HasSubstr("expected a number from 0 to 1, got '5'"));
  EXPECT_THAT(ErrorOf(TwoD("zeta: 0")), HasSubstr("expected a number > 0 and <= 100, got '0'"));
  EXPECT_THAT(ErrorOf(TwoD("false_loss: 101")),
              HasSubstr("expected a number > 0 and <= 100, got '101'"));
  EXPECT_THAT(ErrorOf(TwoD("epsilon: 2")), HasSubstr("expected a number from 0 to 1, got '2'"));
  EXPECT_THAT(ErrorOf(TwoD("refine_eta: -1")),
              HasSubstr("expected a number from 0 to 100, got '-1'"));
  EXPECT_THAT(ErrorOf(TwoD("refine_margin: 3")),
              HasSubstr("expected a number from 0 to 1, got '3'"));
  // The two_d kind's own numbers.
  EXPECT_THAT(ErrorOf(TwoD("train_count: 1000000")),
              HasSubstr("setting 'train_count': expected an integer from 1 to 10000"));
  EXPECT_THAT(ErrorOf(TwoD("test_count: 10001")),
              HasSubstr("setting 'test_count': expected an integer from 0 to 10000"));
  EXPECT_THAT(ErrorOf(TwoD("save_scenes: 5000")),
              HasSubstr("setting 'save_scenes': expected an integer from 0 to 1000"));
  EXPECT_THAT(ErrorOf(TwoD("seed: -1")),
              HasSubstr("setting 'seed': expected an integer from 0 to 1000000000"));
  // Hidden layers: each width and their number are bounded.
  EXPECT_THAT(ErrorOf(TwoD("hidden: \"256,99999999\"")),
              HasSubstr("setting 'hidden': expected a comma-separated list of at most 16 layer "
                        "widths from 1 to 16384 such as 256,256"));
  std::string seventeen = "8";
  for (int i = 1; i < 17; ++i) seventeen += ",8";
  EXPECT_THAT(ErrorOf(TwoD("hidden: \"" + seventeen + "\"")),
              HasSubstr("at most 16 layer widths"));
  EXPECT_EQ(ErrorOf(TwoD("hidden: \"16384,1\"")), "no error");
  // A swept value is checked at its own place in the list.
  EXPECT_EQ(ErrorOf("name: x\nkind: two_d\ngrid:\n  epochs: [200, 2000000]\n"),
            "exp.yaml:4:17: setting 'epochs': expected an integer from 1 to 10000, got "
            "'2000000' (in run epochs=2000000) [settings.epochs]");
}

TEST(LearningSettings, RobotNumbersBeyondTheirMaximumAreRefused) {
  EXPECT_THAT(ErrorOf(Robot("train_scenes: 5000")),
              HasSubstr("setting 'train_scenes': expected an integer from 1 to 1000, got '5000'"));
  EXPECT_THAT(ErrorOf(Robot("test_scenes: 5000")),
              HasSubstr("setting 'test_scenes': expected an integer from 0 to 1000, got '5000'"));
  EXPECT_THAT(ErrorOf(Robot("hold_after_s: 3600")),
              HasSubstr("setting 'hold_after_s': expected a number from 0 to 60, got '3600'"));
  EXPECT_THAT(ErrorOf(Robot("seed: 10000000000")),
              HasSubstr("setting 'seed': expected an integer from 0 to 1000000000"));
  EXPECT_EQ(ErrorOf(Robot("video_seeds: \"0,x\"")),
            "exp.yaml:4:16: setting 'video_seeds': expected a comma-separated list of seeds "
            "from 0 to 1000000000 such as 0,3, got '0,x' (in run single) [settings.video_seeds]");
  // The shared settings are checked for the robot kind too.
  EXPECT_THAT(ErrorOf(Robot("epochs: 99999999999999")),
              HasSubstr("expected an integer from 1 to 10000, got '99999999999999' (in run "
                        "single) [settings.epochs]"));
}

// Settings as the kind's defaults, with `name` set to the string `value`.
runner::Settings DefaultsWith(const runner::ExperimentKind& kind, const std::string& name,
                              const std::string& value) {
  std::vector<runner::Settings::Entry> entries;
  for (const runner::SettingSpec& spec : kind.settings) {
    entries.push_back(runner::DefaultEntry(kind, spec));
    if (spec.name == name) entries.back().value = value;
  }
  return runner::Settings(std::move(entries));
}

// Each setting of `names` (setting, its valid names) set to "bogus" makes `read` throw a
// ConfigError that lists the valid names and carries the setting as field().
template <typename Read>
void ExpectEachEnumRefusesBogus(const runner::ExperimentKind& kind,
                                const std::vector<std::pair<std::string, std::string>>& names,
                                Read read) {
  for (const auto& [name, valid] : names) {
    SCOPED_TRACE(name);
    try {
      read(DefaultsWith(kind, name, "bogus"));
      FAIL() << "no error";
    } catch (const runner::ConfigError& e) {
      EXPECT_THAT(e.what(),
                  HasSubstr("setting '" + name + "': expected one of " + valid + ", got 'bogus'"));
      EXPECT_EQ(e.field(), "settings." + name);
    }
  }
}

TEST(LearningSettings, AnEnumNameOutsideItsTableIsAnErrorNotADefault) {
  const runner::ExperimentKind kind = TwoDKind();
  ExpectEachEnumRefusesBogus(kind,
                             {{"dmp_form", "modified, ijspeert"},
                              {"imitation", "squared, mean_distance"},
                              {"soft", "mean, sum"},
                              {"adversary", "pgd, ascent, random"},
                              {"refine_gradient", "autodiff, adjoint"}},
                             [](const runner::Settings& s) { ReadLearningSettings(s); });
  // The choices a file may use are the table's names.
  for (const runner::SettingSpec& spec : kind.settings) {
    if (spec.name == "adversary") {
      EXPECT_EQ(spec.choices, (std::vector<std::string>{"pgd", "ascent", "random"}));
    }
  }
}

TEST(LearningSettings, RobotEnumNamesOutsideTheirTablesAreErrors) {
  const runner::ExperimentKind kind = robot::RobotKind();
  ExpectEachEnumRefusesBogus(kind,
                             {{"carrier", "pr2, floating_hands"},
                              {"controller", "joint_trajectory, position_servo"},
                              {"inputs", "ground_truth, camera"},
                              {"pour_style", "tip_early, careful"}},
                             kind.validate);
}

}  // namespace
}  // namespace ltldmp::experiments
