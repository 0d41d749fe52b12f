#include "experiments/robot/scene_config.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::robot {
namespace {

using runner::Quote;
using runner::SourceLocation;
using runner::ThrowConfigError;

// What a key holds and where to put it.
struct Field {
  enum class Kind { kDouble, kInt, kVector, kBox } kind;
  double* number = nullptr;
  int* integer = nullptr;
  double* vector = nullptr;  // `size` contiguous doubles (Eigen storage)
  int size = 0;
  sim::Box3* box = nullptr;
};

Field Double(double& v) { return Field{Field::Kind::kDouble, &v, nullptr, nullptr, 0, nullptr}; }
Field Int(int& v) { return Field{Field::Kind::kInt, nullptr, &v, nullptr, 0, nullptr}; }
template <typename Vector>
Field Vec(Vector& v) {
  return Field{Field::Kind::kVector,       nullptr, nullptr, v.data(),
               static_cast<int>(v.size()), nullptr};
}
Field Range(sim::Box3& b) { return Field{Field::Kind::kBox, nullptr, nullptr, nullptr, 0, &b}; }

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  sim::SceneSpec Parse(const std::string& text);

 private:
  SourceLocation At(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null()) return SourceLocation{file_, 1, 1, ""};
    return SourceLocation{file_, mark.line + 1, mark.column + 1, ""};
  }

  static std::string Describe(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Scalar:
        return Quote(node.Scalar());
      case YAML::NodeType::Sequence:
        return node.size() == 0 ? "an empty list" : "a list";
      case YAML::NodeType::Map:
        return node.size() == 0 ? "an empty map" : "a map";
      default:
        return "nothing";
    }
  }

  double Number(const YAML::Node& node, const SourceLocation& where,
                const std::string& what) const {
    if (!node.IsScalar()) ThrowConfigError(where, what, "a number", Describe(node));
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      ThrowConfigError(where, what, "a number", Quote(text));
    }
    if (!std::isfinite(v) || errno == ERANGE)
      ThrowConfigError(where, what, "a finite number", Quote(text));
    return v;
  }

  void Read(const YAML::Node& node, const SourceLocation& where, const std::string& what,
            const Field& field) const {
    switch (field.kind) {
      case Field::Kind::kDouble:
        *field.number = Number(node, where, what);
        return;
      case Field::Kind::kInt: {
        const double v = Number(node, where, what);
        if (v != std::floor(v) || std::abs(v) > 1e9)
          ThrowConfigError(where, what, "an integer", Quote(node.Scalar()));
        *field.integer = static_cast<int>(v);
        return;
      }
      case Field::Kind::kVector: {
        const std::string expected = "a list of " + std::to_string(field.size) + " numbers";
        if (!node.IsSequence() || static_cast<int>(node.size()) != field.size) {
          ThrowConfigError(
              where, what, expected,
              node.IsSequence() ? "a list of " + std::to_string(node.size()) : Describe(node));
        }
        for (int i = 0; i < field.size; ++i) {
          const YAML::Node item = node[static_cast<size_t>(i)];
          field.vector[i] = Number(item, At(item), what + "[" + std::to_string(i) + "]");
        }
        return;
      }
      case Field::Kind::kBox: {
        std::map<std::string, Field> keys = {{"lo", Vec(field.box->lo)},
                                             {"hi", Vec(field.box->hi)}};
        ReadMap(node, where, what, keys, "a map {lo: [x, y, z], hi: [x, y, z]}");
        return;
      }
    }
  }

  // Reads the map `node` whose keys must be among `fields`; records where every key is.
  void ReadMap(const YAML::Node& node, const SourceLocation& where, const std::string& path,
               const std::map<std::string, Field>& fields, const std::string& expected) const {
    if (!node.IsMap())
      ThrowConfigError(where, path.empty() ? "scene file" : path, expected, Describe(node));
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const SourceLocation key_at = At(it->first);
      const std::string what = path.empty() ? "scene file" : path;
      if (!it->first.IsScalar())
        ThrowConfigError(key_at, what, "a name as key", Describe(it->first));
      const std::string key = it->first.Scalar();
      const auto found = fields.find(key);
      if (found == fields.end()) {
        std::string names;
        for (const auto& [name, unused] : fields) names += (names.empty() ? "" : ", ") + name;
        ThrowConfigError(key_at, what, "one of the keys " + names, "unknown key " + Quote(key));
      }
      if (!seen.insert(key).second)
        ThrowConfigError(key_at, what, "each key once", Quote(key) + " again");
      const std::string full = path.empty() ? key : path + "." + key;
      const SourceLocation value_at = it->second.IsNull() ? key_at : At(it->second);
      locations_[full] = value_at;
      Read(it->second, value_at, full, found->second);
    }
  }

  // The place of the YAML value SceneSpec::Validate complained about ("pour.ball_count",
  // "reach.bowl_range.lo", "pour.container_inner_size[1]"): the longest recorded prefix.
  SourceLocation PlaceOf(std::string field) const {
    while (!field.empty()) {
      const auto found = locations_.find(field);
      if (found != locations_.end()) return found->second;
      const size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos) break;
      field = field.substr(0, cut);
    }
    return SourceLocation{file_, 1, 1, ""};
  }

  std::string file_;
  mutable std::map<std::string, SourceLocation> locations_;
};

sim::SceneSpec Reader::Parse(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const SourceLocation where{file_, e.mark.line + 1, e.mark.column + 1, ""};
    ThrowConfigError(where, "YAML", "valid YAML", e.msg);
  }
  sim::SceneSpec spec;
  if (!root.IsMap())
    ThrowConfigError(At(root), "scene file", "a map with a 'task' key", Describe(root));
  const YAML::Node task = root["task"];
  if (!task) ThrowConfigError(At(root), "scene file", "a 'task' key (pour or reach)", "none");
  const SourceLocation task_at = At(task);
  if (!task.IsScalar() || (task.Scalar() != "pour" && task.Scalar() != "reach")) {
    ThrowConfigError(task_at, "task", "pour or reach", Describe(task));
  }
  spec.task = task.Scalar() == "pour" ? sim::Task::kPour : sim::Task::kReach;

  sim::PourSpec& p = spec.pour;
  sim::ReachSpec& r = spec.reach;
  const std::map<std::string, Field> pour = {
      {"ball_count", Int(p.ball_count)},
      {"ball_radius_m", Double(p.ball_radius_m)},
      {"ball_density_kg_m3", Double(p.ball_density_kg_m3)},
      {"cup_inner_radius_m", Double(p.cup_inner_radius_m)},
      {"cup_height_m", Double(p.cup_height_m)},
      {"cup_wall_count", Int(p.cup_wall_count)},
      {"cup_wall_thickness_m", Double(p.cup_wall_thickness_m)},
      {"cup_bottom_thickness_m", Double(p.cup_bottom_thickness_m)},
      {"cup_in_tool", Vec(p.cup_in_tool)},
      {"container_inner_size", Vec(p.container_inner_size)},
      {"container_wall_thickness_m", Double(p.container_wall_thickness_m)},
      {"container_in_tool", Vec(p.container_in_tool)},
      {"left_start_base", Vec(p.left_start_base)},
      {"right_hold_base", Vec(p.right_hold_base)},
      {"pour_roll_rad", Double(p.pour_roll_rad)},
      {"left_start_jitter", Range(p.left_start_jitter)},
      {"container_jitter", Range(p.container_jitter)},
      {"settle_s", Double(p.settle_s)},
  };
  const std::map<std::string, Field> reach = {
      {"table_center_xy", Vec(r.table_center_xy)},
      {"table_size_xy", Vec(r.table_size_xy)},
      {"table_height_m", Double(r.table_height_m)},
      {"start_base", Vec(r.start_base)},
      {"start_jitter", Range(r.start_jitter)},
      {"red_cube_size_m", Double(r.red_cube_size_m)},
      {"red_cube_range", Range(r.red_cube_range)},
      {"bowl_radius_m", Double(r.bowl_radius_m)},
      {"bowl_height_m", Double(r.bowl_height_m)},
      {"bowl_range", Range(r.bowl_range)},
      {"green_cube_size_m", Double(r.green_cube_size_m)},
      {"green_cube_range", Range(r.green_cube_range)},
      {"reach_tolerance_m", Double(r.reach_tolerance_m)},
  };
  // Top level: the scalars plus the two task maps, which are read with their own key sets.
  std::map<std::string, Field> top = {
      {"torso_lift_m", Double(spec.torso_lift_m)},
      {"episode_duration_s", Double(spec.episode_duration_s)},
      {"episode_samples", Int(spec.episode_samples)},
      {"timestep_s", Double(spec.timestep_s)},
  };
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    const SourceLocation key_at = At(it->first);
    if (key == "task") continue;
    if (key == "pour" || key == "reach") {
      if ((key == "pour") != (spec.task == sim::Task::kPour)) {
        ThrowConfigError(key_at, key,
                         "only the '" + task.Scalar() + "' map in a " + task.Scalar() + " scene",
                         "a '" + key + "' map");
      }
      const SourceLocation value_at = it->second.IsNull() ? key_at : At(it->second);
      ReadMap(it->second, value_at, key, key == "pour" ? pour : reach, "a map");
      continue;
    }
    const auto found = top.find(key);
    if (found == top.end()) {
      ThrowConfigError(key_at, "scene file",
                       "one of the keys task, torso_lift_m, episode_duration_s, episode_samples, "
                       "timestep_s, pour, reach",
                       "unknown key " + Describe(it->first));
    }
    const SourceLocation value_at = it->second.IsNull() ? key_at : At(it->second);
    locations_[key] = value_at;
    Read(it->second, value_at, key, found->second);
  }
  try {
    spec.Validate();
  } catch (const std::invalid_argument& e) {
    // "SceneSpec.<field>: expected X, got Y" -> "file:line:col: <field>: expected X, got Y".
    std::string message = e.what();
    const std::string prefix = "SceneSpec.";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    const std::string field = message.substr(0, message.find(':'));
    throw runner::ConfigError(PlaceOf(field).ToString() + ": " + message);
  }
  return spec;
}

}  // namespace

sim::SceneSpec ParseSceneConfig(const std::string& text, const std::string& file) {
  return Reader(file).Parse(text);
}

sim::SceneSpec LoadSceneConfig(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ThrowConfigError(SourceLocation{"", 0, 0, path.string()}, "scene file", "a readable file",
                     "cannot open it");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSceneConfig(text.str(), path.string());
}

}  // namespace ltldmp::experiments::robot
