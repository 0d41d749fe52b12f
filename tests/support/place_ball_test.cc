#include "tests/support/place_ball.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "sim/tasks/scene_spec.h"

namespace ltldmp::test {
namespace {

TEST(PlaceBall, PutsOneBallWhereAndHowFastItIsAskedAndNoOtherOne) {
  sim::SceneSpec spec;
  spec.pour.ball_count = 2;
  const sim::Scene scene(spec, sim::SampleLayout(spec, 0));
  sim::MjDataPtr data = scene.MakeInitialState();
  const mjModel& m = scene.model();
  mj_forward(&m, data.get());
  const int other = scene.ball_bodies()[0];
  const Eigen::Vector3d other_before(data->xpos + 3 * other);
  const Eigen::Vector3d position(1.5, -0.5, 0.3), velocity(0.2, -0.1, -1.0);
  PlaceBall(scene, *data, 1, position, velocity);
  mj_forward(&m, data.get());
  const int body = scene.ball_bodies()[1];
  EXPECT_EQ(Eigen::Vector3d(data->xpos + 3 * body), position);
  EXPECT_EQ(Eigen::Vector3d(data->xquat + 4 * body).norm(), 1.0);
  EXPECT_EQ(data->xquat[4 * body], 1.0);  // unrotated
  const int dof = m.jnt_dofadr[m.body_jntadr[body]];
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(data->qvel[dof + k], velocity[k]) << k;
    EXPECT_EQ(data->qvel[dof + 3 + k], 0) << k;
  }
  EXPECT_EQ(Eigen::Vector3d(data->xpos + 3 * other), other_before);
  EXPECT_THROW(PlaceBall(scene, *data, 2, position, velocity), std::out_of_range);
}

}  // namespace
}  // namespace ltldmp::test
