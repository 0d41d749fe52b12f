#include "experiments/robot/robot_learning.h"

#include <cmath>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::experiments::robot {

std::string RobotTaskName(RobotTask task) { return task == RobotTask::kPour ? "pour" : "reach"; }

RobotTask ParseRobotTask(const std::string& name) {
  if (name == "pour") return RobotTask::kPour;
  if (name == "reach") return RobotTask::kReach;
  throw base::InputError("unknown robot task '" + name + "' (expected pour or reach)");
}

std::vector<std::string> ObjectNames(RobotTask task) {
  if (task == RobotTask::kPour) return {"container"};
  return {"bowl", "green", "red"};
}

learn::train::InputLayout RobotLayout(RobotTask task) {
  std::vector<learn::train::InputSlice> slices = {{"start", 0, 6}, {"goal", 6, 6}};
  int offset = 12;
  for (const std::string& name : ObjectNames(task)) {
    slices.push_back({name, offset, 3});
    offset += 3;
  }
  return learn::train::InputLayout(std::move(slices), "start", "goal");
}

Eigen::MatrixXd ToLearned(const Eigen::MatrixXd& poses) {
  if (poses.cols() != 6) {
    throw base::InputError("expected a T x 6 pose trajectory, got " + std::to_string(poses.cols()) +
                           " columns");
  }
  Eigen::MatrixXd learned = poses;
  learned.rightCols(3) /= M_PI;
  return learned;
}

Eigen::MatrixXd FromLearned(const Eigen::MatrixXd& learned) {
  if (learned.cols() != 6) {
    throw base::InputError("expected a T x 6 learned trajectory, got " +
                           std::to_string(learned.cols()) + " columns");
  }
  Eigen::MatrixXd poses = learned;
  poses.rightCols(3) *= M_PI;
  return poses;
}

Eigen::VectorXd RobotInputs(RobotTask task, const Eigen::MatrixXd& demonstration_learned,
                            const std::vector<std::pair<std::string, Eigen::Vector3d>>& objects) {
  if (demonstration_learned.cols() != 6 || demonstration_learned.rows() < 2) {
    throw base::InputError("RobotInputs: expected a T x 6 demonstration with T >= 2, got " +
                           std::to_string(demonstration_learned.rows()) + " x " +
                           std::to_string(demonstration_learned.cols()));
  }
  const std::vector<std::string> names = ObjectNames(task);
  Eigen::VectorXd inputs(12 + 3 * static_cast<int>(names.size()));
  inputs.head(6) = demonstration_learned.row(0).transpose();
  inputs.segment(6, 6) = demonstration_learned.bottomRows(1).transpose();
  for (size_t i = 0; i < names.size(); ++i) {
    bool found = false;
    for (const auto& [name, position] : objects) {
      if (name != names[i]) continue;
      inputs.segment(12 + 3 * static_cast<int>(i), 3) = position;
      found = true;
    }
    if (!found) {
      throw base::InputError("RobotInputs: the " + RobotTaskName(task) +
                             " task needs the object '" + names[i] + "'");
    }
  }
  return inputs;
}

std::string DefaultSpec(RobotTask task) {
  if (task == RobotTask::kPour) {
    // "Don't tip the cup until you are over the container": unless the tool is within 6 cm of
    // the container's centre horizontally and 15 cm above its bottom (the cup hangs 5 cm below
    // the tool; the rim is 10 cm high), the roll stays under 0.1 pi = 18 degrees (a full cup
    // starts to lose balls near 30). The paper's formula has the same shape (far or below ->
    // upright). Three conjuncts make the motion one the arm can follow, found by executing it
    // (the paper leaves this open): near the container stay above its rim (a refined motion
    // otherwise passes under it and the arm hits the container), at most 2 cm per sample
    // (0.4 m/s) and a roll rate of at most 0.03 pi per sample (108 degrees/s); without them the
    // position servo tracks refined pours 6-11 cm off and they spill 19-83 of 100 balls.
    return "G((norm(p[0:2] - container[0:2]) > 0.06 | p[2] < container[2] + 0.15) -> "
           "p[3] <= 0.1) & "
           "G(norm(p[0:2] - container[0:2]) < 0.2 -> p[2] >= container[2] + 0.12) & "
           "G(norm(d(p[0:3])) <= 0.02) & G(abs(d(p[3])) <= 0.03)";
  }
  // Clearance 0.15 m from the bowl's centre; the green cube visited within 1 cm.
  return "G(norm(p[0:3] - bowl) >= 0.15) & F(norm(p[0:3] - green) <= 0.01)";
}

}  // namespace ltldmp::experiments::robot
