#include "learn/demos/scene.h"

#include <cmath>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::learn::demos {
namespace {

std::string ValidNames() {
  std::string names;
  for (std::string_view name : kSceneConstantNames) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}

}  // namespace

int SceneInputOffset(std::string_view name) {
  for (std::size_t k = 0; k < kSceneConstantNames.size(); ++k) {
    if (kSceneConstantNames[k] == name) return static_cast<int>(2 * k);
  }
  throw base::InputError("unknown scene constant '" + std::string(name) +
                         "'; expected one of: " + ValidNames());
}

Eigen::VectorXd Scene2d::Inputs() const {
  Eigen::VectorXd inputs(kNumInputs);
  inputs << start, goal, objects[0], objects[1], objects[2];
  return inputs;
}

Scene2d Scene2d::FromInputs(const Eigen::VectorXd& inputs) {
  if (inputs.size() != kNumInputs) {
    throw base::InputError("Scene2d::FromInputs: expected " + std::to_string(kNumInputs) +
                           " values (start, goal, o1, o2, o3 as x y pairs), got " +
                           std::to_string(inputs.size()));
  }
  for (Eigen::Index k = 0; k < inputs.size(); ++k) {
    if (!std::isfinite(inputs(k))) {
      throw base::InputError("Scene2d::FromInputs: value " + std::to_string(k) + " (" +
                             std::string(kSceneConstantNames[k / 2]) + (k % 2 == 0 ? ".x" : ".y") +
                             ") must be finite");
    }
  }
  Scene2d scene;
  scene.start = inputs.segment<2>(0);
  scene.goal = inputs.segment<2>(2);
  for (int k = 0; k < 3; ++k) scene.objects[k] = inputs.segment<2>(4 + 2 * k);
  return scene;
}

Eigen::Vector2d Scene2d::Constant(std::string_view name) const {
  const int offset = SceneInputOffset(name);
  switch (offset) {
    case 0:
      return start;
    case 2:
      return goal;
    default:
      return objects[(offset - 4) / 2];
  }
}

std::vector<std::pair<std::string, Eigen::VectorXd>> Scene2d::NamedConstants() const {
  std::vector<std::pair<std::string, Eigen::VectorXd>> constants;
  constants.reserve(kSceneConstantNames.size());
  for (std::string_view name : kSceneConstantNames) {
    constants.emplace_back(std::string(name), Eigen::VectorXd(Constant(name)));
  }
  return constants;
}

}  // namespace ltldmp::learn::demos
