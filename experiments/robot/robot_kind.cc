#include "experiments/robot/robot_kind.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "base/parse_number.h"
#include "experiments/episode_metrics.h"
#include "experiments/episode_recording.h"
#include "experiments/learning_settings.h"
#include "experiments/robot/robot_run.h"
#include "experiments/robot/scene_config.h"
#include "learn/ltl/compile.h"
#include "robomimic/dataset.h"
#include "sim/data_dir.h"
#include "sim/tasks/trajectory_io.h"

namespace ltldmp::experiments::robot {
namespace {

using runner::IntegerRange;
using runner::Named;
using runner::NamesOf;
using runner::NumberRange;
using runner::SettingType;

// sim's own tables, next to its enums.
constexpr const auto& kCarriers = sim::kCarrierNames;
constexpr const auto& kControllers = sim::kArmControlNames;
constexpr const auto& kTimings = sim::kTimingNames;
constexpr const auto& kAccelerationLimits = sim::kAccelerationLimitsNames;
constexpr const auto& kPourStyles = sim::kPourStyleNames;
constexpr Named<bool> kInputs[] = {{"ground_truth", false}, {"camera", true}};

// Maxima beyond which a value is a typo: 10 to 100 times the committed files' largest
// (train_scenes 50, test_scenes 20, hold_after_s 1); seeds as every kind's.
const IntegerRange kSeed{0, kMaxSeed};
const IntegerRange kTrainScenes{1, 1000};
const IntegerRange kTestScenes{0, 1000};
const NumberRange kHoldAfter{0, 60};  // s
const NumberRange kEffortFraction{0.05, 1};
const IntegerRange kIntervalsPerSegment{1, 100};

std::filesystem::path ScenePath(const runner::Settings& s) {
  const std::string& scene = s.GetString("scene");
  if (!scene.empty()) return scene;
  return sim::ScenesDir() / (s.GetString("task") + ".yaml");
}

// The demonstrations of the `demonstrations` file (robomimic HDF5) for scenes of `scene`.
std::vector<DatasetDemonstration> GivenDemonstrations(const runner::Settings& s,
                                                      const sim::SceneSpec& scene) {
  const std::string& path = s.GetString("demonstrations");
  if (path.empty()) return {};
  return DemonstrationsOf(robomimic::ReadDataset(path), scene, path);
}

RobotConfig ToConfig(const runner::Settings& s) {
  RobotConfig config;
  config.scene = LoadSceneConfig(ScenePath(s));
  config.demonstrations = GivenDemonstrations(s, config.scene);
  config.carrier = s.GetEnum("carrier", kCarriers);
  config.episode.execution.control.mode = s.GetEnum("controller", kControllers);
  config.episode.execution.timing = s.GetEnum("execution", kTimings);
  config.episode.execution.retiming.effort_fraction = s.GetDouble("effort_fraction");
  config.episode.execution.retiming.acceleration =
      s.GetEnum("acceleration_limits", kAccelerationLimits);
  config.episode.execution.retiming.intervals_per_segment =
      static_cast<int>(s.GetInt("retiming_intervals_per_segment"));
  config.mode = s.GetEnum("mode", kRobotModeNames);
  config.seed = static_cast<std::uint64_t>(s.GetInt("seed"));
  config.train_scenes = static_cast<int>(s.GetInt("train_scenes"));
  config.test_scenes = static_cast<int>(s.GetInt("test_scenes"));
  config.spec = s.GetString("spec");
  config.camera_inputs = s.GetEnum("inputs", kInputs);
  config.video_camera = s.GetString("video_camera");
  const LearningConfig learning = ReadLearningSettings(s);
  config.hidden = learning.hidden;
  config.dmp = learning.dmp;
  config.dmp.samples = config.scene.episode_samples;
  config.train = learning.train;
  config.refine = learning.refine;
  config.demonstrator.pour_style = s.GetEnum("pour_style", kPourStyles);
  config.episode.hold_after_s = s.GetDouble("hold_after_s");
  return config;
}

// Whether the run's seed is listed in video_seeds ("0,3,7"); Reject()s a malformed list.
bool WantsVideo(const runner::Settings& s) {
  std::stringstream list(s.GetString("video_seeds"));
  bool listed = false;
  for (std::string item; std::getline(list, item, ',');) {
    std::int64_t seed = -1;
    if (!base::ParseInteger(item, kSeed.minimum, kSeed.maximum, &seed).empty()) {
      s.Reject("video_seeds", "a comma-separated list of seeds from 0 to " +
                                  std::to_string(kSeed.maximum) + " such as 0,3");
    }
    listed = listed || seed == s.GetInt("seed");
  }
  return listed;
}

void Validate(const runner::Settings& s) {
  s.RequireIn("seed", kSeed);
  s.RequireIn("train_scenes", kTrainScenes);
  s.RequireIn("test_scenes", kTestScenes);
  ValidateLearningSettings(s);
  s.RequireIn("hold_after_s", kHoldAfter);
  // The enum settings through their tables.
  const bool on_pr2 = s.GetEnum("carrier", kCarriers) == sim::Carrier::kPr2;
  s.GetEnum("controller", kControllers);
  s.GetEnum("execution", kTimings);
  s.GetEnum("acceleration_limits", kAccelerationLimits);
  s.RequireIn("effort_fraction", kEffortFraction);
  s.RequireIn("retiming_intervals_per_segment", kIntervalsPerSegment);
  s.GetEnum("pour_style", kPourStyles);
  WantsVideo(s);  // checks the list
  if (s.GetString("video_camera") == "head_camera" && !on_pr2) {
    s.Reject("video_camera", "overview with floating hands (the head camera is on the PR-2)");
  }
  if (s.GetEnum("inputs", kInputs) && !on_pr2) {
    s.Reject("inputs", "ground_truth with floating hands (the head camera is on the PR-2)");
  }
  const RobotTask task = ParseRobotTask(s.GetString("task"));
  // The scene file is read here too, so a bad or mismatched one stops the sweep before any run.
  sim::SceneSpec scene;
  try {
    scene = LoadSceneConfig(ScenePath(s));
  } catch (const std::exception& e) {
    s.Reject("scene", std::string("a readable scene file (") + e.what() + ")");
  }
  if ((task == RobotTask::kPour) != (scene.task == sim::Task::kPour)) {
    s.Reject("scene", "a " + RobotTaskName(task) + " scene file for task " + RobotTaskName(task));
  }
  // The demonstrations file too, and that it has enough demos for train_scenes.
  if (!s.GetString("demonstrations").empty()) {
    std::size_t count = 0;
    try {
      count = GivenDemonstrations(s, scene).size();
    } catch (const std::exception& e) {
      s.Reject("demonstrations", std::string("a robomimic HDF5 file of ") + RobotTaskName(task) +
                                     " demonstrations (" + e.what() + ")");
    }
    if (static_cast<std::size_t>(s.GetInt("train_scenes")) > count) {
      s.Reject("train_scenes", "at most the " + std::to_string(count) +
                                   " demonstrations the demonstrations file has to train on");
    }
  }
  if (!s.GetString("spec").empty()) {
    try {
      learn::ltl::CompiledFormula::Compile(s.GetString("spec"), RobotLayout(task).MakeSignature());
    } catch (const std::exception& e) {
      s.Reject("spec", std::string("a formula over p, start, goal and the task's objects (") +
                           e.what() + ")");
    }
  }
}

// Mean over the executed scenes of one number.
template <typename F>
double Mean(const std::vector<ExecutedScene>& scenes, F value) {
  double sum = 0;
  for (const ExecutedScene& scene : scenes) sum += value(scene);
  return scenes.empty() ? std::nan("") : sum / static_cast<double>(scenes.size());
}

void WriteTrajectories(const RobotResult& result, const std::filesystem::path& dir) {
  for (size_t i = 0; i < result.executed.size(); ++i) {
    const ExecutedScene& scene = result.executed[i];
    // One executed scene (Table III): plain names; several: an index per scene.
    const std::string suffix = result.executed.size() == 1 ? "" : "-" + std::to_string(i);
    sim::WriteTrajectoryCsv(scene.demonstration, dir / ("demonstration" + suffix + ".csv"));
    sim::WriteTrajectoryCsv(scene.planned, dir / ("planned" + suffix + ".csv"));
    if (scene.episode.executed.rows() >= 2) {
      sim::PoseTrajectory executed;
      executed.duration_s = scene.planned.duration_s * (scene.episode.executed.rows() - 1) /
                            (scene.planned.poses.rows() - 1);
      executed.poses = scene.episode.executed;
      sim::WriteTrajectoryCsv(executed, dir / ("executed" + suffix + ".csv"));
    }
  }
}

// A results.csv column of the robot kind and how a run's result gives it: a mean over the
// executed scenes of what learning planned, an episode metric (episode_metrics.h, which also
// says how the scenes combine), or a number of the whole run.
// A run's result with its executed scenes' episodes listed once for all the columns.
struct ColumnInput {
  const RobotResult& result;
  std::vector<const sim::EpisodeResult*> episodes;
};

struct RobotColumn {
  std::string name;
  std::function<std::string(const ColumnInput&)> value;
};

RobotColumn Planned(const char* name, double (*value)(const ExecutedScene&)) {
  return {name, [value](const ColumnInput& input) {
            return FormatMetric(Mean(input.result.executed, value));
          }};
}

RobotColumn Episode(const char* column) {
  const EpisodeMetric& metric = EpisodeColumn(column);
  return {column, [&metric](const ColumnInput& input) {
            const std::variant<double, std::string> value = AggregateColumn(metric, input.episodes);
            return std::holds_alternative<double>(value) ? FormatMetric(std::get<double>(value))
                                                         : std::get<std::string>(value);
          }};
}

RobotColumn Whole(const char* name, double (*value)(const RobotResult&)) {
  return {name, [value](const ColumnInput& input) { return FormatMetric(value(input.result)); }};
}

// In the order of results.csv (which files in the repository and users' folders have).
const std::vector<RobotColumn>& RobotColumns() {
  static const std::vector<RobotColumn> columns = {
      Planned("planned_imitation", [](const ExecutedScene& e) { return e.imitation; }),
      Planned("planned_constraint_soft", [](const ExecutedScene& e) { return e.constraint_soft; }),
      Planned("planned_constraint_exact",
              [](const ExecutedScene& e) { return e.constraint_exact; }),
      Planned("planned_satisfied",
              [](const ExecutedScene& e) { return e.satisfied ? 1.0 : 0.0; }),
      Planned("executed_exact", [](const ExecutedScene& e) { return e.executed_exact; }),
      Planned("executed_satisfied",
              [](const ExecutedScene& e) { return e.executed_satisfied ? 1.0 : 0.0; }),
      Episode("balls_in_container"),
      Episode("balls_spilled"),
      Episode("balls_in_cup"),
      Episode("target_distance_m"),
      Episode("reached"),
      Episode("bowl_distance_m"),
      Episode("green_distance_m"),
      Episode("visited"),
      Planned("perception_error_m", [](const ExecutedScene& e) { return e.perception_error_m; }),
      Episode("tracking_error_m"),
      Episode("tracking_error_mean_m"),
      Episode("saturated_steps"),
      Episode("peak_effort_ratio"),
      Episode("planned_duration_s"),
      Episode("executed_duration_s"),
      Episode("duration_ratio"),
      Episode("completed"),
      Episode("sim_issues"),
      Episode("first_issue"),
      Whole("train_seconds", [](const RobotResult& r) { return r.training.seconds; }),
      Whole("refine_seconds", [](const RobotResult& r) { return r.refine_seconds; }),
      Episode("sim_seconds"),
      Episode("sim_wall_seconds"),
      Episode("realtime_factor"),
  };
  return columns;
}

// files/<run>/episodes.hdf5: every executed scene's plan (the learned rollout, or the
// demonstration in the demo mode) stepped through its scene as the environments step it
// (episode_recording.h says why stepped), in robomimic's layout. Replaced by a rerun, whose
// results are the same.
void RecordExecuted(const RobotConfig& config, const std::string& scene_path,
                    const RobotResult& result, const std::filesystem::path& file) {
  RecordOptions options;
  options.hold_s = config.episode.hold_after_s;
  robomimic::Dataset dataset;
  for (const ExecutedScene& executed : result.executed) {
    const sim::Scene scene(config.scene, sim::SampleLayout(config.scene, executed.layout_seed),
                           config.carrier);
    if (dataset.env_args.empty()) {
      dataset.env_args = EnvArgsJson(config.scene, scene_path, config.carrier, options, scene);
    }
    dataset.demos.push_back(RecordTrajectory(scene, executed.planned, options));
  }
  if (dataset.demos.empty()) return;
  robomimic::SplitTrainValid(0, &dataset);
  robomimic::WriteDataset(file, dataset, /*overwrite=*/true);
}

runner::RunOutput Run(const runner::Settings& settings, const runner::RunContext& context) {
  RobotConfig config = ToConfig(settings);
  if (WantsVideo(settings)) config.video_dir = context.output_dir().string();
  const RobotResult result = RunRobot(config, [&](double fraction, const std::string& text) {
    context.ReportProgress(fraction, text);
  });
  runner::RunOutput output;
  output.failure = result.failure;
  ColumnInput input{result, {}};
  for (const ExecutedScene& scene : result.executed) input.episodes.push_back(&scene.episode);
  for (const RobotColumn& column : RobotColumns()) {
    output.metrics.push_back({column.name, column.value(input)});
  }
  output.log_header = {"epoch", "train_imitation", "train_constraint_soft",
                       "train_constraint_exact", "test_constraint_soft", "seconds"};
  for (const learn::train::EpochLog& entry : result.training.log) {
    output.log_rows.push_back({std::to_string(entry.epoch), FormatMetric(entry.train.imitation),
                               FormatMetric(entry.train.constraint_soft),
                               FormatMetric(entry.train.constraint_exact),
                               FormatMetric(entry.test.constraint_soft),
                               FormatMetric(entry.seconds)});
  }
  if (settings.GetBool("save_trajectories") && result.failure.empty()) {
    WriteTrajectories(result, context.output_dir());
  }
  if (settings.GetBool("record") && result.failure.empty()) {
    RecordExecuted(config, ScenePath(settings).string(), result,
                   context.output_dir() / "episodes.hdf5");
  }
  return output;
}

}  // namespace

runner::ExperimentKind RobotKind() {
  runner::ExperimentKind kind;
  kind.name = "robot";
  kind.help =
      "The PR-2 experiments (paper section IV-D) in MuJoCo: scenes and scripted demonstrations "
      "from the seed, a network trained on them (demo = execute the demonstration itself, "
      "unconstrained, constrained, adversarial, refined = constrained then Ceres refinement), "
      "the learned motion executed on the simulated robot; reports Ld/Lc of the planned motion, "
      "the spec on the executed one, balls spilled/poured/left (pour), clearance, visit and "
      "reach (reach), tracking error and simulation issues.";
  kind.settings = {
      {"task", SettingType::kString, "pour", "robot task", {"pour", "reach"}},
      {"mode", SettingType::kString, "constrained", "what is executed",
       NamesOf(kRobotModeNames)},
      {"seed", SettingType::kInt, "0", "seed of the scenes, demonstrations and training", {}},
      {"scene", SettingType::kString, "",
       "scene file (YAML); empty: scenes/<task>.yaml of the data folder (installed or built)", {}},
      {"carrier", SettingType::kString, "pr2",
       "who holds the cup / tool: the PR-2 (IK + physics) or floating hands (exact motion)",
       NamesOf(kCarriers)},
      {"controller", SettingType::kString, "joint_trajectory",
       "how the PR-2 arm follows the plan: joint_trajectory (spline, inverse-dynamics "
       "feed-forward, PID with the real PR-2's gains) or position_servo (a simpler "
       "executor: a PD servo to the planned joint positions, no inertial feed-forward; lags "
       "fast plans; for comparison)",
       NamesOf(kControllers)},
      {"execution", SettingType::kString, "retimed",
       "how the plan's timing reaches the motors: retimed (the path re-timed within the arm's "
       "velocity and torque limits, never faster than planned, as a real robot stack does; "
       "floating hands run the same timing) or as_planned (the plan's own timing; torques "
       "beyond the limits are clamped)",
       NamesOf(kTimings)},
      {"effort_fraction", SettingType::kDouble, "0.8",
       "retimed: the share of each motor's effort limit the feed-forward may use (the rest is "
       "the PID's headroom)", {}},
      {"acceleration_limits", SettingType::kString, "none",
       "retimed: joint acceleration (and velocity) limits besides the URDF's: none (velocity "
       "and torque limits only) or pr2_moveit (the PR-2 MoveIt configuration's, slower: it "
       "slows even the scripted demonstrations)",
       NamesOf(kAccelerationLimits)},
      {"retiming_intervals_per_segment", SettingType::kInt, "4",
       "retimed: grid intervals per plan segment", {}},
      {"train_scenes", SettingType::kInt, "1", "scenes to train on (1: one-shot)", {}},
      {"test_scenes", SettingType::kInt, "0",
       "unseen scenes to execute (0: execute the training scene)", {}},
      {"spec", SettingType::kString, "",
       "formula over p (learned space), start, goal and the objects; empty: the task's", {}},
      {"inputs", SettingType::kString, "ground_truth",
       "object positions fed to the network: the simulator's (ground_truth) or estimated from "
       "the PR-2 head camera's colour and depth images (camera; needs carrier pr2)",
       NamesOf(kInputs)},
      {"video_seeds", SettingType::kString, "",
       "comma-separated seeds whose runs also write files/<run>/episode.mp4 (empty: none)", {}},
      {"video_camera", SettingType::kString, "overview", "camera of the videos",
       {"overview", "head_camera"}},
      {"pour_style", SettingType::kString, "tip_early",
       "scripted demonstrator: tip_early (the paper's failure) or careful",
       NamesOf(kPourStyles)},
      {"hold_after_s", SettingType::kDouble, "1", "seconds held at the last pose", {}},
      {"save_trajectories", SettingType::kBool, "true",
       "write demonstration.csv, planned.csv and executed.csv into files/<run>/", {}},
      {"demonstrations", SettingType::kString, "",
       "robomimic HDF5 file (ltldmp record, ltldmp.sim.export_hdf5) whose demos are the "
       "training scenes (the first train_scenes of mask/train, each in its layout_seed's "
       "layout); empty: the scripted demonstrations of the seed's scenes", {}},
      {"record", SettingType::kBool, "false",
       "write files/<run>/episodes.hdf5: each executed plan stepped through its scene, in "
       "robomimic's HDF5 layout (docs/hdf5.md)", {}},
  };
  const std::vector<runner::SettingSpec> shared = LearningSettings();
  kind.settings.insert(kind.settings.end(), shared.begin(), shared.end());
  for (const RobotColumn& column : RobotColumns()) kind.metrics.push_back(column.name);
  kind.run = Run;
  kind.validate = Validate;
  return kind;
}

}  // namespace ltldmp::experiments::robot
