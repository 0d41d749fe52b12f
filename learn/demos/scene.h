#pragma once
// The scene of a 2-D task (paper section IV-A): where the motion starts and must end, and
// three objects o1, o2, o3 in the unit square. Scene2d::Inputs() is what the network sees;
// the names below are those the tasks' specifications use: the signal `p` (the 2-D
// trajectory, T x 2) and the constants `start`, `goal`, `o1`, `o2`, `o3` (2 values each).
// A scene describes; a demonstration or a rollout is produced for it.

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::learn::demos {

// Name of the trajectory signal in the specifications (T x 2).
inline constexpr std::string_view kTrajectorySignal = "p";
// Names of the scene constants in the specifications, in the order of Scene2d::Inputs().
inline constexpr std::array<std::string_view, 5> kSceneConstantNames = {"start", "goal", "o1", "o2",
                                                                        "o3"};

struct Scene2d {
  // Number of values in Inputs(): start, goal, o1, o2, o3 as (x, y) pairs.
  static constexpr int kNumInputs = 10;

  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  // o1, o2, o3. o1 is the attractor the demonstration passes through; what o2 and o3 are
  // depends on the task (see tasks.h).
  std::array<Eigen::Vector2d, 3> objects = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                            Eigen::Vector2d::Zero()};

  // [start.x, start.y, goal.x, goal.y, o1.x, o1.y, o2.x, o2.y, o3.x, o3.y] (kNumInputs values).
  Eigen::VectorXd Inputs() const;

  // Inverse of Inputs(). Throws base::InputError when `inputs` does not have kNumInputs
  // values or one is not finite.
  static Scene2d FromInputs(const Eigen::VectorXd& inputs);

  // The value of a constant by name ("start", "goal", "o1", "o2", "o3"). Throws
  // base::InputError for another name, listing the valid ones.
  Eigen::Vector2d Constant(std::string_view name) const;

  // (name, value) for every constant, in the order of kSceneConstantNames.
  std::vector<std::pair<std::string, Eigen::VectorXd>> NamedConstants() const;
};

// Offset of a constant's x value in Scene2d::Inputs() (start 0, goal 2, o1 4, o2 6, o3 8): the
// slice an adversary perturbs when a formula names the constant. Throws base::InputError
// for an unknown name.
int SceneInputOffset(std::string_view name);

}  // namespace ltldmp::learn::demos
