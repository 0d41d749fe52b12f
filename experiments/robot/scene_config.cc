#include "experiments/robot/scene_config.h"

#include <map>
#include <vector>

#include "experiments/runner/yaml_input.h"

namespace ltldmp::experiments::robot {
namespace {

using runner::FieldAt;
using runner::IntegerRange;
using runner::NumberRange;
using runner::SourceLocation;
using runner::YamlEntry;
using runner::YamlMap;
using runner::YamlValue;

// The largest values a scene file may hold. A scene is physical: nothing in it is kilometres
// or thousands of balls, so anything beyond these (10 to 100 times what scenes/*.yaml use) is
// a typo, refused before MuJoCo builds a model from it. The lower ends and the relations
// between fields (a ball fits the cup, lo <= hi) are SceneSpec::Validate's.
constexpr double kMaxPosition = 10;  // m or rad: poses, offsets, ranges, the table's place
constexpr double kMaxSize = 1;       // m: a ball, the cup, a cube, the bowl
constexpr double kMaxSeconds = 100;  // s: an episode, the settling time
const NumberRange kPosition{-kMaxPosition, kMaxPosition};
const NumberRange kSize{0, kMaxSize};
const NumberRange kLength{0, kMaxPosition};  // m: the table, the container
const NumberRange kDuration{0, kMaxSeconds};

// What a key holds, where to put it and the values it allows.
struct Field {
  enum class Kind { kDouble, kInt, kVector, kBox };
  Kind kind = Kind::kDouble;
  double* number = nullptr;
  int* integer = nullptr;
  double* vector = nullptr;  // `size` contiguous doubles (Eigen storage)
  int size = 0;
  sim::Box3* box = nullptr;
  NumberRange numbers;    // kDouble, kVector, kBox
  IntegerRange integers;  // kInt
};

Field Double(double& v, const NumberRange& range) {
  Field field;
  field.kind = Field::Kind::kDouble;
  field.number = &v;
  field.numbers = range;
  return field;
}
Field Int(int& v, std::int64_t minimum, std::int64_t maximum) {
  Field field;
  field.kind = Field::Kind::kInt;
  field.integer = &v;
  field.integers = IntegerRange{minimum, maximum};
  return field;
}
template <typename Vector>
Field Vec(Vector& v, const NumberRange& range) {
  Field field;
  field.kind = Field::Kind::kVector;
  field.vector = v.data();
  field.size = static_cast<int>(v.size());
  field.numbers = range;
  return field;
}
Field Range(sim::Box3& b, const NumberRange& range) {
  Field field;
  field.kind = Field::Kind::kBox;
  field.box = &b;
  field.numbers = range;
  return field;
}

constexpr const auto& kTasks = sim::kTaskNames;

class Reader {
 public:
  sim::SceneSpec Parse(const std::string& text, const std::string& file);

 private:
  void Read(const YamlValue& value, const Field& field) {
    locations_[value.place.field] = value.place.at;
    switch (field.kind) {
      case Field::Kind::kDouble:
        *field.number = runner::ReadNumber(value, field.numbers);
        return;
      case Field::Kind::kInt:
        *field.integer = static_cast<int>(runner::ReadInteger(value, field.integers));
        return;
      case Field::Kind::kVector: {
        const std::vector<double> numbers =
            runner::ReadNumbers(value, static_cast<size_t>(field.size), field.numbers);
        for (int i = 0; i < field.size; ++i) field.vector[i] = numbers[static_cast<size_t>(i)];
        return;
      }
      case Field::Kind::kBox:
        ReadMap(
            value,
            {{"lo", Vec(field.box->lo, field.numbers)}, {"hi", Vec(field.box->hi, field.numbers)}},
            "a map {lo: [x, y, z], hi: [x, y, z]}");
        return;
    }
  }

  // Reads the map `value`, whose keys must be among `fields`.
  void ReadMap(const YamlValue& value, const std::map<std::string, Field>& fields,
               const std::string& expected) {
    const YamlMap map(value, expected);
    std::vector<std::string> keys;
    for (const auto& [key, unused] : fields) keys.push_back(key);
    map.AllowOnly(keys);
    for (const YamlEntry& entry : map.entries()) Read(entry.value, fields.at(entry.key));
  }

  // The place of the YAML value SceneSpec::Validate complained about ("pour.ball_count",
  // "reach.bowl_range.lo", "pour.container_inner_size[1]"): the longest recorded prefix, or
  // the file's start for a default the file left alone.
  SourceLocation PlaceOf(std::string field, const std::string& file) const {
    while (!field.empty()) {
      const auto found = locations_.find(field);
      if (found != locations_.end()) return found->second;
      const size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos) break;
      field = field.substr(0, cut);
    }
    return SourceLocation{file, 1, 1, ""};
  }

  std::map<std::string, SourceLocation> locations_;
};

sim::SceneSpec Reader::Parse(const std::string& text, const std::string& file) {
  const YamlValue document = runner::LoadYamlDocument(text, file, "scene file");
  const YamlMap top(document, "a map with a 'task' key");
  const YamlEntry* task = top.Find("task");
  if (task == nullptr) document.place.Reject("a 'task' key (pour or reach)", "none");
  sim::SceneSpec spec;
  spec.task = runner::ReadEnum(task->value, kTasks);
  const std::string task_name = sim::TaskName(spec.task);

  sim::PourSpec& p = spec.pour;
  sim::ReachSpec& r = spec.reach;
  const std::map<std::string, Field> pour = {
      {"ball_count", Int(p.ball_count, 1, 10000)},
      {"ball_radius_m", Double(p.ball_radius_m, kSize)},
      {"ball_density_kg_m3", Double(p.ball_density_kg_m3, NumberRange{0, 100000})},
      {"cup_inner_radius_m", Double(p.cup_inner_radius_m, kSize)},
      {"cup_height_m", Double(p.cup_height_m, kSize)},
      {"cup_wall_count", Int(p.cup_wall_count, 6, 1000)},
      {"cup_wall_thickness_m", Double(p.cup_wall_thickness_m, kSize)},
      {"cup_bottom_thickness_m", Double(p.cup_bottom_thickness_m, kSize)},
      {"cup_in_tool", Vec(p.cup_in_tool, kPosition)},
      {"container_inner_size", Vec(p.container_inner_size, kLength)},
      {"container_wall_thickness_m", Double(p.container_wall_thickness_m, kSize)},
      {"container_in_tool", Vec(p.container_in_tool, kPosition)},
      {"left_start_base", Vec(p.left_start_base, kPosition)},
      {"right_hold_base", Vec(p.right_hold_base, kPosition)},
      {"pour_roll_rad", Double(p.pour_roll_rad, kPosition)},
      {"left_start_jitter", Range(p.left_start_jitter, kPosition)},
      {"container_jitter", Range(p.container_jitter, kPosition)},
      {"settle_s", Double(p.settle_s, kDuration)},
  };
  const std::map<std::string, Field> reach = {
      {"table_center_xy", Vec(r.table_center_xy, kPosition)},
      {"table_size_xy", Vec(r.table_size_xy, kLength)},
      {"table_height_m", Double(r.table_height_m, kLength)},
      {"start_base", Vec(r.start_base, kPosition)},
      {"start_jitter", Range(r.start_jitter, kPosition)},
      {"red_cube_size_m", Double(r.red_cube_size_m, kSize)},
      {"red_cube_range", Range(r.red_cube_range, kPosition)},
      {"bowl_radius_m", Double(r.bowl_radius_m, kSize)},
      {"bowl_height_m", Double(r.bowl_height_m, kSize)},
      {"bowl_range", Range(r.bowl_range, kPosition)},
      {"green_cube_size_m", Double(r.green_cube_size_m, kSize)},
      {"green_cube_range", Range(r.green_cube_range, kPosition)},
      {"reach_tolerance_m", Double(r.reach_tolerance_m, kSize)},
  };
  // Top level: the scalars plus the two task maps, which are read with their own key sets.
  const std::map<std::string, Field> scalars = {
      {"torso_lift_m", Double(spec.torso_lift_m, NumberRange{0, 0.33})},
      {"episode_duration_s", Double(spec.episode_duration_s, kDuration)},
      {"episode_samples", Int(spec.episode_samples, 2, 10000)},
      {"timestep_s", Double(spec.timestep_s, NumberRange{0, 0.01})},
  };
  top.AllowOnly({"task", "torso_lift_m", "episode_duration_s", "episode_samples", "timestep_s",
                 "pour", "reach"});
  for (const YamlEntry& entry : top.entries()) {
    if (entry.key == "task") continue;
    if (entry.key == "pour" || entry.key == "reach") {
      if (entry.key != task_name) {
        FieldAt{entry.key_at, entry.key, ""}.Reject(
            "only the '" + task_name + "' map in a " + task_name + " scene",
            "a '" + entry.key + "' map");
      }
      locations_[entry.key] = entry.value.place.at;
      ReadMap(entry.value, entry.key == "pour" ? pour : reach, "a map");
      continue;
    }
    Read(entry.value, scalars.at(entry.key));
  }
  try {
    spec.Validate();
  } catch (const sim::InvalidSceneSpec& e) {
    runner::ThrowConfigError(PlaceOf(e.field(), file), e.field(), e.expected(), e.got(), e.field());
  }
  return spec;
}

}  // namespace

sim::SceneSpec ParseSceneConfig(const std::string& text, const std::string& file) {
  return Reader().Parse(text, file);
}

sim::SceneSpec LoadSceneConfig(const std::filesystem::path& path) {
  return ParseSceneConfig(runner::ReadYamlFile(path.string(), "scene file"), path.string());
}

}  // namespace ltldmp::experiments::robot
