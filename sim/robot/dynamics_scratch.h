#pragma once
// A scratch copy of a model for kinematics and inverse dynamics only: the constraint solver,
// contacts and joint limits are disabled and there is no room for constraint rows, so its
// mjData is small whatever the scene's contact budget (a pour scene's own mjData holds
// njmax x njmax solver matrices, ~100 MB at 100 balls). IK (sim/robot/arm_ik.h) and the arm
// controller's feed-forward (sim/robot/arm_controller.h) compute here, never on the simulation's
// data, so they cannot disturb it and cost no large allocation.

#include <mujoco/mujoco.h>

#include "sim/mujoco_model.h"

namespace ltldmp::sim {

class DynamicsScratch {
 public:
  /// Copies `model` (mj_copyModel) and makes a data for the copy, with qpos at the model's
  /// qpos0. Throws MujocoError if MuJoCo cannot allocate either.
  explicit DynamicsScratch(const mjModel& model);

  /// Same indices, sizes and bodies as the original model; only options and sizes differ.
  const mjModel& model() const { return *model_; }
  mjData& data() { return *data_; }
  const mjData& data() const { return *data_; }

  /// Copies the positions of a data of the original model (all joints) and zeroes velocities.
  void CopyPositions(const mjData& source);

 private:
  MjModelPtr model_;
  MjDataPtr data_;
};

}  // namespace ltldmp::sim
