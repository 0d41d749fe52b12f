#include "sim/tasks/scene_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "base/input_error.h"
#include "sim/robot/pose.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr int kNumTrials = 500;

bool Within(const Eigen::Vector3d& v, const Box3& box) {
  return (v.array() >= box.lo.array()).all() && (v.array() <= box.hi.array()).all();
}

TEST(SceneSpec, DefaultsAreValidForBothTasks) {
  SceneSpec spec;
  EXPECT_NO_THROW(spec.Validate());
  spec.task = Task::kReach;
  EXPECT_NO_THROW(spec.Validate());
}

TEST(SceneSpec, ValidateNamesTheBadFieldAndTheValue) {
  SceneSpec spec;
  spec.pour.ball_count = 0;
  EXPECT_THAT([&] { spec.Validate(); },
              ThrowsMessage<base::InputError>("SceneSpec.pour.ball_count: expected >= 1, got 0"));
  spec = SceneSpec();
  spec.reach.bowl_range.lo.x() = 1.0;  // above hi
  EXPECT_THAT([&] { spec.Validate(); },
              ThrowsMessage<base::InputError>(HasSubstr(
                  "SceneSpec.reach.bowl_range: expected lo <= hi in every coordinate, got lo 1")));
  spec = SceneSpec();
  spec.pour.ball_radius_m = 0.03;  // two balls wider than the cup
  EXPECT_THAT([&] { spec.Validate(); },
              ThrowsMessage<base::InputError>(HasSubstr("SceneSpec.pour.ball_radius_m")));
  spec = SceneSpec();
  spec.episode_duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { spec.Validate(); },
              ThrowsMessage<base::InputError>(
                  HasSubstr("SceneSpec.episode_duration_s: expected a finite value > 0, got nan")));
}

TEST(SceneSpec, ValidateGivesTheFieldAsData) {
  SceneSpec spec;
  spec.reach.table_size_xy[1] = -1;
  try {
    spec.Validate();
    FAIL() << "no error";
  } catch (const InvalidSceneSpec& e) {
    EXPECT_EQ(e.field(), "reach.table_size_xy[1]");
    EXPECT_EQ(e.expected(), "a finite value > 0");
    EXPECT_EQ(e.got(), "-1");
    EXPECT_EQ(std::string(e.what()),
              "SceneSpec.reach.table_size_xy[1]: expected a finite value > 0, got -1");
  }
}

TEST(UniformFromBits, MapsTheExtremesIntoTheInterval) {
  EXPECT_EQ(UniformFromBits(0, -1.0, 2.0), -1.0);
  const double top = UniformFromBits(~std::uint64_t{0}, -1.0, 2.0);
  EXPECT_LE(top, 2.0);
  EXPECT_GT(top, 2.0 - 1e-12);
  EXPECT_EQ(UniformFromBits(12345, 0.5, 0.5), 0.5);
}

TEST(WorldFromTorso, IsTheUrdfOffsetAboveBaseFootprint) {
  const Eigen::Vector3d torso = WorldFromTorso(0.15);
  EXPECT_DOUBLE_EQ(torso.x(), -0.05);
  EXPECT_DOUBLE_EQ(torso.y(), 0.0);
  EXPECT_NEAR(torso.z(), 0.051 + 0.739675 + 0.15, 1e-12);
  EXPECT_NEAR((TorsoFromBase(Eigen::Vector3d(0.532, 0.4, 0.777), 0.15) -
               Eigen::Vector3d(0.582, 0.4, 0.777 - 0.889675))
                  .norm(),
              0.0, 1e-12);
}

TEST(SampleLayout, SameSeedGivesTheSameLayoutBitForBit) {
  for (Task task : {Task::kPour, Task::kReach}) {
    SceneSpec spec;
    spec.task = task;
    const SceneLayout a = SampleLayout(spec, 42);
    const SceneLayout b = SampleLayout(spec, 42);
    EXPECT_EQ(a.left_start, b.left_start);
    EXPECT_EQ(a.right_hold, b.right_hold);
    EXPECT_EQ(a.container, b.container);
    EXPECT_EQ(a.red_cube, b.red_cube);
    EXPECT_EQ(a.bowl, b.bowl);
    EXPECT_EQ(a.green_cube, b.green_cube);
    const SceneLayout c = SampleLayout(spec, 43);
    EXPECT_NE(a.left_start, c.left_start);
  }
}

TEST(SampleLayout, PourPosesStayWithinTheirJitterOverManySeeds) {
  SceneSpec spec;
  const XyzRpy left0 = BaseLinkToTorso(spec.pour.left_start_base, spec.torso_lift_m);
  const XyzRpy right0 = BaseLinkToTorso(spec.pour.right_hold_base, spec.torso_lift_m);
  for (std::uint64_t seed = 0; seed < kNumTrials; ++seed) {
    const SceneLayout layout = SampleLayout(spec, seed);
    EXPECT_TRUE(Within((layout.left_start - left0).head<3>(), spec.pour.left_start_jitter))
        << "seed " << seed;
    EXPECT_TRUE(Within((layout.right_hold - right0).head<3>(), spec.pour.container_jitter))
        << "seed " << seed;
    EXPECT_EQ(layout.left_start.tail<3>(), left0.tail<3>());
    // The container hangs below the right tool (its yaw does not move the vertical offset).
    EXPECT_NEAR(layout.container.z(), layout.right_hold.z() + spec.pour.container_in_tool.z(),
                1e-12);
  }
}

TEST(SampleLayout, ReachObjectsStayWithinTheirRangesOverManySeeds) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const ReachSpec& r = spec.reach;
  const Eigen::Vector3d to_base = -TorsoFromBase(Eigen::Vector3d::Zero(), spec.torso_lift_m);
  for (std::uint64_t seed = 0; seed < kNumTrials; ++seed) {
    const SceneLayout layout = SampleLayout(spec, seed);
    const Eigen::Vector3d red = layout.red_cube + to_base;
    const Eigen::Vector3d bowl = layout.bowl + to_base;
    const Eigen::Vector3d green = layout.green_cube + to_base;
    EXPECT_TRUE(Within(Eigen::Vector3d(red.x(), red.y(), 0), r.red_cube_range)) << seed;
    EXPECT_TRUE(Within(Eigen::Vector3d(bowl.x(), bowl.y(), 0), r.bowl_range)) << seed;
    EXPECT_TRUE(Within(Eigen::Vector3d(green.x(), green.y(), 0), r.green_cube_range)) << seed;
    EXPECT_NEAR(red.z(), r.table_height_m + r.red_cube_size_m / 2, 1e-12);
    EXPECT_NEAR(bowl.z(), r.table_height_m + r.bowl_height_m / 2, 1e-12);
    const Eigen::Vector3d start = layout.left_start.head<3>() + to_base;
    EXPECT_TRUE(Within(start - r.start_base.head<3>(), r.start_jitter)) << seed;
  }
}

}  // namespace
}  // namespace ltldmp::sim
