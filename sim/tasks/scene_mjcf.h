#pragma once
// The MJCF document of a task scene: the static part (scenes/<task>.xml: floor, table, lights,
// the `overview` camera) with the generated parts spliced in: the robot (sim/robot/pr2_mjcf.h,
// cup and container attached to its palms) or floating hands, the cup as a box bottom and a
// ring of thin box walls, N ball particles as free bodies, the container, the reach objects at
// the layout's positions. Written with sim/mjcf_writer.h. Scene (scene.h) compiles it; what
// the bodies are and how they collide is described there.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::sim {

/// Room for constraint rows and contacts written into the document: tiny on purpose, because
/// MuJoCo's compiler builds a throw-away mjData of the document's size (8 % of a pour's CPU
/// time with the full size). Scene sets the real sizes on the compiled model; sizes are only
/// read when an mjData is made.
inline constexpr int kCompileNjmax = 64;
inline constexpr int kCompileNconmax = 16;

/// Full path of a scene's MJCF part: pour.xml or reach.xml in ScenesDir() (sim/data_dir.h;
/// throws base::InputError when the data folder is not found).
std::string SceneMjcfPath(Task task);

/// Ball centres in the cup frame (centre of the bottom's top face, axis z): hexagonal layers
/// from the bottom up, slightly jittered (seeded by `seed`) so the stack collapses into a
/// random packing instead of balancing in columns. spec.ball_count of them.
std::vector<Eigen::Vector3d> BallLattice(const PourSpec& spec, std::uint64_t seed);

/// The whole document for `spec` (validated: base::InputError naming the field) placed as
/// `layout` says, with the tools carried by `carrier`. Throws MujocoError if the scene file is
/// missing or lacks its <mujoco>, </worldbody> or </mujoco>.
std::string SceneMjcf(const SceneSpec& spec, const SceneLayout& layout, Carrier carrier);

}  // namespace ltldmp::sim
