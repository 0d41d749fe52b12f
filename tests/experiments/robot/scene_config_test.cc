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
              ThrowsMessage<ConfigError>(HasSubstr(
                  "s.yaml:3:3: unknown key in pour: expected one of ball_count, "
                  "ball_density_kg_m3, ball_radius_m, container_in_tool")));
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  ball_cnt: 40\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("settle_s, got 'ball_cnt'")));
  EXPECT_THAT([] { ParseSceneConfig("task: reach\nbogus: 1\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(
                  "s.yaml:2:1: unknown key at the top level: expected one of task, torso_lift_m, "
                  "episode_duration_s, episode_samples, timestep_s, pour, reach, got 'bogus'"));
  EXPECT_THAT(
      [] {
        ParseSceneConfig("task: reach\nreach:\n  bowl_range: {lo: [0, 0, 0], mid: 1}\n",
                         "s.yaml");
      },
      ThrowsMessage<ConfigError>("s.yaml:3:31: unknown key in reach.bowl_range: expected one of "
                                 "hi, lo, got 'mid'"));
}

TEST(SceneConfig, BadValuesNameFileLineColumnAndField) {
  EXPECT_THAT([] { ParseSceneConfig("task: pour\npour:\n  ball_count: 0\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(
                  "s.yaml:3:15: pour.ball_count: expected an integer from 1 to 10000, got '0'"));
  EXPECT_THAT(
      [] { ParseSceneConfig("task: pour\npour:\n  ball_radius_m: big\n", "s.yaml"); },
      ThrowsMessage<ConfigError>(
          "s.yaml:3:18: pour.ball_radius_m: expected a number from 0 to 1, got 'big'"));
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
                  "s.yaml:3:19: pour.cup_wall_count: expected an integer from 6 to 1000, got "
                  "'2.5'"));
}

TEST(SceneConfig, TaskIsRequiredAndMustMatchItsMap) {
  EXPECT_THAT([] { ParseSceneConfig("pour: {}\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("expected a 'task' key (pour or reach)")));
  EXPECT_THAT([] { ParseSceneConfig("task: stir\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(
                  "s.yaml:1:7: task: expected one of pour, reach, got 'stir'"));
  EXPECT_THAT(
      [] { ParseSceneConfig("task: reach\npour: {}\n", "s.yaml"); },
      ThrowsMessage<ConfigError>(HasSubstr("s.yaml:2:1: pour: expected only the 'reach' map")));
}

TEST(SceneConfig, RepeatedKeysAreErrorsAtEveryLevel) {
  EXPECT_THAT([] { ParseSceneConfig("task: pour\ntimestep_s: 0.001\ntimestep_s: 0.002\n", "s"); },
              ThrowsMessage<ConfigError>("s:3:1: scene file: expected each key once, got "
                                         "'timestep_s' again (first at line 2, column 1)"));
  EXPECT_THAT([] { ParseSceneConfig("task: pour\ntask: reach\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("got 'task' again")));
  EXPECT_THAT(
      [] { ParseSceneConfig("task: pour\npour:\n  settle_s: 1\n  settle_s: 2\n", "s.yaml"); },
      ThrowsMessage<ConfigError>(
          "s.yaml:4:3: pour: expected each key once, got 'settle_s' again (first at line 3, "
          "column 3)"));
  EXPECT_THAT(
      [] {
        ParseSceneConfig("task: pour\npour:\n  container_jitter: {lo: [0, 0, 0], lo: [1, 1, 1]}\n",
                         "s.yaml");
      },
      ThrowsMessage<ConfigError>(HasSubstr("s.yaml:3:37: pour.container_jitter: expected each "
                                           "key once, got 'lo' again")));
}

// What a scene error says and which field it names.
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseSceneConfig(yaml, "s.yaml");
  } catch (const ConfigError& e) {
    return std::string(e.what()) + " [" + e.field() + "]";
  }
  return "no error";
}

TEST(SceneConfig, ValuesBeyondTheirMaximumAreTypos) {
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  ball_count: 1000000\n"),
            "s.yaml:3:15: pour.ball_count: expected an integer from 1 to 10000, got '1000000' "
            "[pour.ball_count]");
  EXPECT_EQ(ErrorOf("task: pour\nepisode_duration_s: 5e6\n"),
            "s.yaml:2:21: episode_duration_s: expected a number from 0 to 100, got '5e6' "
            "[episode_duration_s]");
  EXPECT_EQ(ErrorOf("task: pour\nepisode_samples: 100000\n"),
            "s.yaml:2:18: episode_samples: expected an integer from 2 to 10000, got '100000' "
            "[episode_samples]");
  EXPECT_EQ(ErrorOf("task: pour\ntimestep_s: 0.1\n"),
            "s.yaml:2:13: timestep_s: expected a number from 0 to 0.01, got '0.1' [timestep_s]");
  EXPECT_EQ(ErrorOf("task: reach\nreach:\n  start_base: [0.5, 0.3, 85, 0, 0, 0]\n"),
            "s.yaml:3:26: reach.start_base[2]: expected a number from -10 to 10, got '85' "
            "[reach.start_base[2]]");
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  ball_density_kg_m3: 1e7\n"),
            "s.yaml:3:23: pour.ball_density_kg_m3: expected a number from 0 to 100000, got "
            "'1e7' [pour.ball_density_kg_m3]");
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  ball_radius_m: 0,01\n"),
            "s.yaml:3:18: pour.ball_radius_m: expected a number from 0 to 1, got '0,01' "
            "[pour.ball_radius_m]");
}

TEST(SceneConfig, ValidateErrorsPointAtTheirFieldThroughField) {
  // SceneSpec::Validate names the field as data; the reader puts the error at its value.
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  cup_inner_radius_m: 0.045\n  ball_radius_m: 0.03\n"),
            "s.yaml:4:18: pour.ball_radius_m: expected < cup_inner_radius_m / 2 (0.0225), got "
            "0.03 [pour.ball_radius_m]");
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  ball_radius_m: 0\n"),
            "s.yaml:3:18: pour.ball_radius_m: expected a finite value > 0, got 0 "
            "[pour.ball_radius_m]");
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  container_inner_size: [0.2, 0, 0.1]\n"),
            "s.yaml:3:25: pour.container_inner_size[1]: expected a finite value > 0, got 0 "
            "[pour.container_inner_size[1]]");
  // A field the file leaves at its default: the nearest place the file has, its map.
  EXPECT_EQ(ErrorOf("task: pour\npour:\n  cup_inner_radius_m: 0.01\n"),
            "s.yaml:3:3: pour.ball_radius_m: expected < cup_inner_radius_m / 2 (0.005), got "
            "0.0075 [pour.ball_radius_m]");
  // And without the map, the start of the file.
  EXPECT_EQ(ErrorOf("task: reach\nepisode_samples: 2\n"), "no error");
}

TEST(SceneConfig, BrokenYamlAndMissingFileAreReported) {
  EXPECT_THAT([] { ParseSceneConfig("task: [pour\n", "s.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("s.yaml:")));
  EXPECT_THAT([] { LoadSceneConfig("/nonexistent/scene.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("/nonexistent/scene.yaml")));
}

}  // namespace
}  // namespace ltldmp::experiments::robot
