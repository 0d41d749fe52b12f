#pragma once
// Reads a scene's YAML part (scenes/pour.yaml, scenes/reach.yaml) into a sim::SceneSpec. The
// keys mirror SceneSpec's fields (sim/tasks/scene_spec.h): top level `task`, `torso_lift_m`,
// `episode_duration_s`, `episode_samples`, `timestep_s`, and the maps `pour` and `reach` whose
// keys are the fields of PourSpec / ReachSpec. Vectors are YAML lists (3 numbers, 2 for the
// table's xy, 6 for poses), ranges are maps {lo: [x, y, z], hi: [x, y, z]}. Keys left out keep
// SceneSpec's defaults; `task` is required. Every number has a maximum beyond which it can only
// be a typo (scene_config.cc: 10 to 100 times what scenes/*.yaml hold). Unknown or repeated
// keys, wrong types, values out of range and values SceneSpec::Validate rejects are
// runner::ConfigError "file:line:col: what: expected ..., got ...", pointing at the offending
// key or value, with field() the value's path ("pour.ball_count", "reach.start_base[2]").

#include <filesystem>
#include <string>

#include "sim/tasks/scene_spec.h"

namespace ltldmp::experiments::robot {

/// Parses YAML text; `file` names it in messages. Throws runner::ConfigError.
sim::SceneSpec ParseSceneConfig(const std::string& text, const std::string& file);

/// Reads and parses a scene file; throws runner::ConfigError also if it cannot be read.
sim::SceneSpec LoadSceneConfig(const std::filesystem::path& path);

}  // namespace ltldmp::experiments::robot
