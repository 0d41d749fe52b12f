#include "experiments/robot/scene_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::robot {
namespace {

using runner::ConfigError;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(SceneConfig, ShippedFilesParseToTheSpecDefaults) {
  const sim::SceneSpec defaults;
  const sim::SceneSpec pour = LoadSceneConfig(LTLDMP_SCENES_DIR "/pour.yaml");
  EXPECT_EQ(pour.task, sim::Task::kPour);
  EXPECT_EQ(pour.pour.ball_count, 100);
  EXPECT_EQ(pour.episode_samples, 100);
  EXPECT_EQ(pour.pour.cup_in_tool, defaults.pour.cup_in_tool);
  EXPECT_EQ(pour.pour.left_start_base, defaults.pour.left_start_base);
  EXPECT_EQ(pour.pour.container_jitter.hi, defaults.pour.container_jitter.hi);
  EXPECT_EQ(pour.pour.pour_roll_rad, defaults.pour.pour_roll_rad);
  const sim::SceneSpec reach = LoadSceneConfig(LTLDMP_SCENES_DIR "/reach.yaml");
  EXPECT_EQ(reach.task, sim::Task::kReach);
  EXPECT_EQ(reach.reach.bowl_range.lo, defaults.reach.bowl_range.lo);
  EXPECT_EQ(reach.reach.start_base, defaults.reach.start_base);
  EXPECT_EQ(reach.reach.bowl_radius_m, defaults.reach.bowl_radius_m);
}

TEST(SceneConfig, KeysLeftOutKeepTheDefaults) {
  const sim::SceneSpec spec = ParseSceneConfig("task: pour\npour:\n  ball_count: 40\n", "s.yaml");
  EXPECT_EQ(spec.pour.ball_count, 40);
  EXPECT_EQ(spec.pour.cup_wall_count, sim::SceneSpec().pour.cup_wall_count);
}

TEST(SceneConfig, UnknownKeyIsAnErrorWithItsPlace) {
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  ball_cnt: 40\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("s.yaml:3:3: pour: expected one of the keys")));
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  ball_cnt: 40\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("got unknown key 'ball_cnt'")));
  EXPECT_THAT([] { ParseSceneConfig("task: reach\nbogus: 1\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("s.yaml:2:1: scene file: expected one of")));
}

TEST(SceneConfig, BadValuesNameFileLineColumnAndField) {
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  ball_count: 0\n", "s.yaml"); },
              ThrowsMessage<ConfigError>("s.yaml:3:15: pour.ball_count: expected >= 1, got 0"));
  EXPECT_THAT(
      [] { ParseSceneConfig("task: pour\npour:\n  ball_radius_m: big\n", "s.yaml"); },
      ThrowsMessage<ConfigError>("s.yaml:3:18: pour.ball_radius_m: expected a number, got 'big'"));
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  cup_in_tool: [1, 2]\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(
                  "s.yaml:3:16: pour.cup_in_tool: expected a list of 3 numbers, got a list of 2"));
  EXPECT_THAT(
      [] {
        ParseSceneConfig("task: reach\nreach:\n  bowl_range: {lo: [1, 0, 0], hi: [0.5, 0, 0]}\n",
                         "s.yaml");
      },
      ThrowsMessage<ConfigError>(HasSubstr("s.yaml:3:15: reach.bowl_range: expected lo <= hi")));
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  cup_wall_count: 2.5\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(
                  "s.yaml:3:19: pour.cup_wall_count: expected an integer, got '2.5'"));
}

TEST(SceneConfig, TaskIsRequiredAndMustMatchItsMap) {
  EXPECT_THAT([] { ParseSceneConfig("pour: {}\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("expected a 'task' key (pour or reach)")));
  EXPECT_THAT([] { ParseSceneConfig("task: stir\n", "s.yaml"); },
              ThrowsMessage<ConfigError>("s.yaml:1:7: task: expected pour or reach, got 'stir'"));
  EXPECT_THAT(
      [] { ParseSceneConfig("task: reach\npour: {}\n", "s.yaml"); },
      ThrowsMessage<ConfigError>(HasSubstr("s.yaml:2:1: pour: expected only the 'reach' map")));
}

TEST(SceneConfig, BrokenYamlAndMissingFileAreReported) {
  EXPECT_THAT([] { ParseSceneConfig("task: [pour\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("s.yaml:")));
  EXPECT_THAT([] { LoadSceneConfig("/nonexistent/scene.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("/nonexistent/scene.yaml")));
}

}  // namespace
}  // namespace ltldmp::experiments::robot
