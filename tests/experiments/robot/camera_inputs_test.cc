#include "experiments/robot/camera_inputs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "experiments/robot/robot_learning.h"
#include "experiments/robot/robot_run.h"
#include "experiments/robot/scene_config.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::experiments::robot {
namespace {

using ::testing::HasSubstr;

// The committed scene (scenes/<task>.yaml) on the PR-2 at the layout of `seed`, with few balls
// so that settling them is quick.
std::unique_ptr<sim::Scene> MakeScene(const std::string& task, std::uint64_t seed) {
  sim::SceneSpec spec =
      LoadSceneConfig(std::filesystem::path(LTLDMP_SCENES_DIR) / (task + ".yaml"));
  spec.pour.ball_count = 4;
  spec.pour.settle_s = 0.1;
  return std::make_unique<sim::Scene>(spec, sim::SampleLayout(spec, seed), sim::Carrier::kPr2);
}

RobotTask TaskOf(const sim::Scene& scene) {
  return scene.spec().task == sim::Task::kPour ? RobotTask::kPour : RobotTask::kReach;
}

void ExpectAllWithinACentimetre(const std::string& task, std::uint64_t seed) {
  const auto scene = MakeScene(task, seed);
  const CameraInputs inputs = EstimateSceneObjects(*scene);
  EXPECT_TRUE(inputs.failure.empty()) << task << " seed " << seed << ": " << inputs.failure;
  for (const ObjectEstimate& estimate : inputs.estimates) {
    EXPECT_TRUE(estimate.found) << task << " seed " << seed << ": " << estimate.reason;
    EXPECT_LT(estimate.error_m, 0.01)
        << task << " seed " << seed << " " << estimate.name << ": estimate "
        << estimate.estimate_torso.transpose() << ", truth " << estimate.truth_torso.transpose();
  }
  EXPECT_LT(inputs.max_error_m, 0.01);
}

TEST(EstimateSceneObjects, FindsTheHeldContainerWithinACentimetreForSeveralSeeds) {
  for (std::uint64_t seed : {0u, 1u, 2u}) ExpectAllWithinACentimetre("pour", seed);
}

TEST(EstimateSceneObjects, FindsTheBowlAndBothCubesWithinACentimetreForSeveralSeeds) {
  for (std::uint64_t seed : {0u, 1u, 2u}) ExpectAllWithinACentimetre("reach", seed);
}

TEST(EstimateSceneObjects, ReturnsTheObjectsOfSceneObjectsInItsOrder) {
  for (const std::string task : {"pour", "reach"}) {
    const auto scene = MakeScene(task, 4);
    const CameraInputs inputs = EstimateSceneObjects(*scene);
    const auto truth = SceneObjects(TaskOf(*scene), scene->layout());
    ASSERT_EQ(inputs.objects.size(), truth.size()) << task;
    ASSERT_EQ(inputs.estimates.size(), truth.size()) << task;
    for (size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(inputs.objects[i].first, truth[i].first) << task;
      EXPECT_EQ(inputs.estimates[i].name, truth[i].first) << task;
      EXPECT_EQ(inputs.estimates[i].truth_torso, truth[i].second) << task;
      EXPECT_EQ(inputs.objects[i].second, inputs.estimates[i].estimate_torso) << task;
    }
  }
}

TEST(EstimateSceneObjects, EstimateMovesWithTheLayout) {
  for (const std::string task : {"pour", "reach"}) {
    const auto a = MakeScene(task, 5);
    const auto b = MakeScene(task, 6);
    const CameraInputs first = EstimateSceneObjects(*a);
    const CameraInputs second = EstimateSceneObjects(*b);
    ASSERT_EQ(first.estimates.size(), second.estimates.size());
    for (size_t i = 0; i < first.estimates.size(); ++i) {
      const Eigen::Vector3d moved =
          second.estimates[i].estimate_torso - first.estimates[i].estimate_torso;
      const Eigen::Vector3d truth_moved =
          second.estimates[i].truth_torso - first.estimates[i].truth_torso;
      // The layouts differ by centimetres; the estimate follows to within 1.5 cm.
      ASSERT_GT(truth_moved.norm(), 0.005) << task << " " << first.estimates[i].name;
      EXPECT_GT(moved.norm(), 0.0) << task << " " << first.estimates[i].name;
      EXPECT_LT((moved - truth_moved).norm(), 0.015)
          << task << " " << first.estimates[i].name << ": moved " << moved.transpose()
          << ", truth moved " << truth_moved.transpose();
    }
  }
}

TEST(EstimateSceneObjects, TwoCallsGiveIdenticalResults) {
  const auto scene = MakeScene("reach", 7);
  const sim::MjDataPtr data = scene->MakeInitialState();
  const CameraInputs first = EstimateSceneObjects(*scene, *data);
  const CameraInputs second = EstimateSceneObjects(*scene, *data);
  ASSERT_EQ(first.estimates.size(), second.estimates.size());
  for (size_t i = 0; i < first.estimates.size(); ++i) {
    EXPECT_EQ(first.estimates[i].estimate_torso, second.estimates[i].estimate_torso);
    EXPECT_EQ(first.estimates[i].pixels, second.estimates[i].pixels);
  }
  EXPECT_EQ(first.max_error_m, second.max_error_m);
}

TEST(EstimateSceneObjects, ObjectWhoseColourIsAbsentIsReportedByName) {
  const auto scene = MakeScene("reach", 0);
  CameraInputsOptions options;
  options.red_cube = HsvTarget(60.0, 5.0, 0.9, 0.1);  // pure yellow: nothing in the reach scene
  const CameraInputs inputs = EstimateSceneObjects(*scene, options);
  ASSERT_EQ(inputs.estimates.size(), 3u);
  const ObjectEstimate& red = inputs.estimates[2];
  EXPECT_EQ(red.name, "red");
  EXPECT_FALSE(red.found);
  EXPECT_THAT(red.reason, HasSubstr("red not found in camera 'head_camera'"));
  EXPECT_TRUE(std::isnan(inputs.objects[2].second.x()));
  EXPECT_TRUE(std::isinf(inputs.max_error_m));
  EXPECT_TRUE(inputs.estimates[0].found);  // the others are still measured
  EXPECT_TRUE(inputs.estimates[1].found);
  EXPECT_EQ(inputs.failure, red.reason);
  try {
    RequireAllFound(inputs);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera inputs: red not found"));
  }
}

TEST(RequireAllFound, ReturnsTheObjectsWhenEverythingWasFound) {
  const auto scene = MakeScene("pour", 0);
  const CameraInputs inputs = EstimateSceneObjects(*scene);
  const auto& objects = RequireAllFound(inputs);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].first, "container");
}

TEST(CameraInputsOptions, ValidateNamesTheBadField) {
  CameraInputsOptions options;
  options.width = 0;
  try {
    options.Validate();
    FAIL() << "expected base::InputError";
  } catch (const base::InputError& e) {
    EXPECT_STREQ(e.what(), "CameraInputsOptions.width: expected >= 1, got 0");
  }
  options = CameraInputsOptions();
  options.component_fraction = 0.0;
  EXPECT_THROW(
      {
        try {
          options.Validate();
        } catch (const base::InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("CameraInputsOptions.component_fraction"));
          throw;
        }
      },
      base::InputError);
  options = CameraInputsOptions();
  options.bowl.hue_tolerance_deg = -1.0;
  EXPECT_THROW(
      {
        try {
          options.Validate();
        } catch (const base::InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("CameraInputsOptions.bowl: "));
          throw;
        }
      },
      base::InputError);
}

TEST(EstimateSceneObjects, RejectsAContainerWithoutASquareFootprint) {
  sim::SceneSpec spec = LoadSceneConfig(std::filesystem::path(LTLDMP_SCENES_DIR) / "pour.yaml");
  spec.pour.ball_count = 4;
  spec.pour.settle_s = 0.1;
  spec.pour.container_inner_size.x() = 0.2;
  const sim::Scene scene(spec, sim::SampleLayout(spec, 0), sim::Carrier::kPr2);
  const sim::MjDataPtr data = scene.MakeInitialState();
  try {
    EstimateSceneObjects(scene, *data);
    FAIL() << "expected base::InputError";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SceneSpec.pour.container_inner_size: expected a square"));
  }
}

TEST(EstimateSceneObjects, UnknownCameraThrowsNamingIt) {
  const auto scene = MakeScene("reach", 0);
  const sim::MjDataPtr data = scene->MakeInitialState();
  CameraInputsOptions options;
  options.camera = "no_such_camera";
  EXPECT_THROW(
      {
        try {
          EstimateSceneObjects(*scene, *data, options);
        } catch (const base::InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("no_such_camera"));
          EXPECT_THAT(e.what(), HasSubstr("head_camera"));
          throw;
        }
      },
      base::InputError);
}

// Error statistics over 20 layouts of each scene and the time per call (the report's numbers):
// --gtest_also_run_disabled_tests --gtest_filter='*ErrorStatistics*'.
TEST(EstimateSceneObjects, DISABLED_ErrorStatistics) {
  for (const std::string task : {"pour", "reach"}) {
    std::vector<std::string> names;
    std::vector<double> sum, max, sum_sim, max_sim;
    double seconds = 0;
    const int kSeeds = 20;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const auto scene = MakeScene(task, static_cast<std::uint64_t>(seed));
      const sim::MjDataPtr data = scene->MakeInitialState();
      const auto start = std::chrono::steady_clock::now();
      CameraInputsOptions options;
      options.keep_frame = seed == 0 && std::getenv("LTLDMP_CAMERA_DUMP") != nullptr;
      const CameraInputs inputs = EstimateSceneObjects(*scene, *data, options);
      if (options.keep_frame) {
        const std::string path =
            std::string(std::getenv("LTLDMP_CAMERA_DUMP")) + "/" + task + ".ppm";
        std::FILE* file = std::fopen(path.c_str(), "wb");
        ASSERT_NE(file, nullptr) << path;
        std::fprintf(file, "P6\n%d %d\n255\n", inputs.frame.width, inputs.frame.height);
        std::fwrite(inputs.frame.rgb.data(), 1, inputs.frame.rgb.size(), file);
        std::fclose(file);
        const std::string depth_path =
            std::string(std::getenv("LTLDMP_CAMERA_DUMP")) + "/" + task + "_depth.f32";
        std::FILE* depth_file = std::fopen(depth_path.c_str(), "wb");
        ASSERT_NE(depth_file, nullptr) << depth_path;
        std::fwrite(inputs.frame.depth_m.data(), sizeof(float), inputs.frame.depth_m.size(),
                    depth_file);
        std::fclose(depth_file);
      }
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (names.empty()) {
        for (const auto& e : inputs.estimates) names.push_back(e.name);
        sum.assign(names.size(), 0);
        max = sum_sim = max_sim = sum;
      }
      for (size_t i = 0; i < names.size(); ++i) {
        const ObjectEstimate& e = inputs.estimates[i];
        EXPECT_TRUE(e.found) << task << " " << seed << ": " << e.reason;
        const double sim_error = (e.estimate_torso - e.simulated_torso).norm();
        sum[i] += e.error_m;
        max[i] = std::max(max[i], e.error_m);
        sum_sim[i] += sim_error;
        max_sim[i] = std::max(max_sim[i], sim_error);
        const Eigen::Vector3d d = e.estimate_torso - e.truth_torso;
        std::printf(
            "%s seed %2d %-9s pixels %6d error %.4f m (%+.4f %+.4f %+.4f; vs simulated body "
            "%.4f m)\n",
            task.c_str(), seed, e.name.c_str(), e.pixels, e.error_m, d.x(), d.y(), d.z(),
            sim_error);
      }
    }
    for (size_t i = 0; i < names.size(); ++i) {
      std::printf(
          "%s %-9s vs layout: mean %.4f max %.4f m; vs simulated body: mean %.4f max %.4f m\n",
          task.c_str(), names[i].c_str(), sum[i] / kSeeds, max[i], sum_sim[i] / kSeeds, max_sim[i]);
    }
    std::printf("%s: %.3f s per EstimateSceneObjects(scene, data) call\n", task.c_str(),
                seconds / kSeeds);
  }
}

}  // namespace
}  // namespace ltldmp::experiments::robot
