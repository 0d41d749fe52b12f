#pragma once
// The PR-2 tasks as learning problems (paper section IV-D): what the network sees, the space the
// DMP moves in, and the specifications. Kept apart from the simulator so that the mapping from
// a scene to inputs and back from a learned motion to a 6-D end-effector trajectory is one
// small, tested piece.
//
// Learned space: the tool pose in the torso frame with positions in metres and the three angles
// divided by pi, as the paper normalises the rotational axes to [-1, 1] (Fig. 8). Without the
// scaling the imitation loss would weigh a radian of roll like a metre of travel.
//
// Inputs: `start` (6, the demonstration's first pose), `goal` (6, its last pose; the DMP's g),
// then the task's objects (3 each, torso frame, metres): pour `container`; reach `bowl`,
// `green`, `red`. Every slice is a constant of the same name in the specification.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "base/input_error.h"
#include "learn/train/input_layout.h"

namespace ltldmp::experiments::robot {

enum class RobotTask { kPour, kReach };

/// "pour" / "reach"; ParseRobotTask throws base::InputError for anything else.
std::string RobotTaskName(RobotTask task);
RobotTask ParseRobotTask(const std::string& name);

/// Names of the task's object inputs, in input order.
std::vector<std::string> ObjectNames(RobotTask task);

/// The input layout for a task (see the header comment).
learn::train::InputLayout RobotLayout(RobotTask task);

/// Poses (T x 6: x y z m, roll pitch yaw rad) <-> learned space (angles / pi).
Eigen::MatrixXd ToLearned(const Eigen::MatrixXd& poses);
Eigen::MatrixXd FromLearned(const Eigen::MatrixXd& learned);

/// The input vector of one scene: start and goal from the demonstration (learned space, T x 6),
/// objects by name in ObjectNames order. Throws base::InputError when an object is missing
/// or the demonstration is not T x 6 with T >= 2.
Eigen::VectorXd RobotInputs(RobotTask task, const Eigen::MatrixXd& demonstration_learned,
                            const std::vector<std::pair<std::string, Eigen::Vector3d>>& objects);

/// The default specification of a task, in the learned space (p[0:3] metres, p[3:6] angle/pi):
/// pour "don't tip the cup until it is over the container" (plus staying above the rim near the
/// container and speed / roll-rate limits the arm can follow; the .cc says why);
/// reach "always keep clear of the bowl and eventually visit the green cube".
std::string DefaultSpec(RobotTask task);

/// The default specs' regions, also drawn in videos: "over the container" is within this
/// horizontal distance of its centre (m); the reach keeps this distance from the bowl's centre.
inline constexpr double kPourOverContainerRadiusM = 0.06;
inline constexpr double kReachBowlClearanceM = 0.15;

}  // namespace ltldmp::experiments::robot
