#pragma once
// Constructed pour states for the tests of the ball counts (sim/tasks/metrics.h, the video's
// caption in render/): one ball of a pour scene put at a position with a velocity. Needs sim/
// (the test target links ltldmp::sim, directly or through render); tests of learn/ must not
// include it.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstddef>

#include "sim/tasks/scene.h"

namespace ltldmp::test {

/// Puts ball `i` (index into scene.ball_bodies()) of `data` at `position` (world frame, m),
/// unrotated, moving at `velocity` (world frame, m/s) without spinning. Positions, contacts
/// and everything derived are stale until the caller's mj_forward.
inline void PlaceBall(const sim::Scene& scene, mjData& data, int i, const Eigen::Vector3d& position,
                      const Eigen::Vector3d& velocity) {
  const mjModel& m = scene.model();
  const int joint = m.body_jntadr[scene.ball_bodies().at(static_cast<std::size_t>(i))];
  const int qadr = m.jnt_qposadr[joint];
  const int dof = m.jnt_dofadr[joint];
  for (int k = 0; k < 3; ++k) {
    data.qpos[qadr + k] = position[k];
    data.qvel[dof + k] = velocity[k];
    data.qvel[dof + 3 + k] = 0;
  }
  data.qpos[qadr + 3] = 1;
  data.qpos[qadr + 4] = data.qpos[qadr + 5] = data.qpos[qadr + 6] = 0;
}

}  // namespace ltldmp::test
