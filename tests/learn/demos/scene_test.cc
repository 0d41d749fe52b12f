#include "learn/demos/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tests/support/error_message.h"

namespace ltldmp::learn::demos {
namespace {

using ::ltldmp::test::ThrowMessage;

Scene2d ExampleScene() {
  Scene2d scene;
  scene.start = {0.01, 0.02};
  scene.goal = {0.91, 0.92};
  scene.objects = {Eigen::Vector2d(0.5, 0.6), Eigen::Vector2d(0.3, 0.4), Eigen::Vector2d(0.7, 0.8)};
  return scene;
}

TEST(Scene2d, InputsAreStartGoalAndTheThreeObjects) {
  const Eigen::VectorXd inputs = ExampleScene().Inputs();
  ASSERT_EQ(inputs.size(), Scene2d::kNumInputs);
  Eigen::VectorXd expected(10);
  expected << 0.01, 0.02, 0.91, 0.92, 0.5, 0.6, 0.3, 0.4, 0.7, 0.8;
  EXPECT_EQ(inputs, expected);
}

TEST(Scene2d, FromInputsInvertsInputs) {
  const Scene2d scene = Scene2d::FromInputs(ExampleScene().Inputs());
  EXPECT_EQ(scene.Inputs(), ExampleScene().Inputs());
}

TEST(Scene2d, FromInputsRejectsWrongSizeAndNonFiniteValues) {
  EXPECT_EQ(ThrowMessage([] { Scene2d::FromInputs(Eigen::VectorXd::Zero(12)); }),
            "Scene2d::FromInputs: expected 10 values (start, goal, o1, o2, o3 as x y pairs), "
            "got 12");
  Eigen::VectorXd inputs = Eigen::VectorXd::Zero(10);
  inputs(7) = INFINITY;
  EXPECT_EQ(ThrowMessage([&] { Scene2d::FromInputs(inputs); }),
            "Scene2d::FromInputs: value 7 (o2.y) must be finite");
}

TEST(Scene2d, ConstantsAreNamedLikeTheSpecifications) {
  const Scene2d scene = ExampleScene();
  const auto constants = scene.NamedConstants();
  ASSERT_EQ(constants.size(), 5u);
  const char* names[] = {"start", "goal", "o1", "o2", "o3"};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(constants[k].first, names[k]);
    EXPECT_EQ(constants[k].second, scene.Inputs().segment<2>(2 * k));
    EXPECT_EQ(SceneInputOffset(names[k]), 2 * k);
  }
  EXPECT_EQ(scene.Constant("o2"), scene.objects[1]);
  EXPECT_EQ(kTrajectorySignal, "p");
}

TEST(Scene2d, UnknownConstantNamesListTheValidOnes) {
  EXPECT_EQ(ThrowMessage([] { SceneInputOffset("o4"); }),
            "unknown scene constant 'o4'; expected one of: start, goal, o1, o2, o3");
  EXPECT_EQ(ThrowMessage([] { ExampleScene().Constant("obstacle"); }),
            "unknown scene constant 'obstacle'; expected one of: start, goal, o1, o2, o3");
}

}  // namespace
}  // namespace ltldmp::learn::demos
