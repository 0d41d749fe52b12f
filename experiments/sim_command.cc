#include "experiments/sim_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <utility>

#include "base/format_number.h"
#include "base/input_error.h"
#include "base/name_table.h"
#include "experiments/enum_option.h"
#include "experiments/json_output.h"
#include "experiments/robot/robot_learning.h"
#include "experiments/robot/scene_config.h"
#include "render/episode_video.h"
#include "sim/tasks/trajectory_io.h"

namespace ltldmp::experiments {
namespace {

// Issues listed in the text output; the JSON lists all of them.
constexpr size_t kMaxTextIssues = 10;

int Fail(std::ostream& err, const std::string& message, int code) {
  err << "error: " << message << "\n";
  return code;
}

// Four significant digits: enough to read, metrics differ in the first two.
std::string Readable(double value) { return base::FormatSignificant(value, 4); }

std::string CarrierName(sim::Carrier carrier) {
  return std::string(base::NameOf(sim::kCarrierNames, carrier));
}

std::string StyleName(sim::PourStyle style) {
  return std::string(base::NameOf(sim::kPourStyleNames, style));
}


double StartOffset(const sim::SceneLayout& layout, const sim::PoseTrajectory& trajectory) {
  return (trajectory.poses.row(0).head<3>().transpose() - layout.left_start.head<3>()).norm();
}

double RealtimeFactor(const sim::EpisodeResult& result) {
  return result.wall_seconds > 0 ? result.sim_seconds / result.wall_seconds : 0.0;
}

void PrintText(const SimArgs& args, const sim::SceneSpec& spec, const sim::SceneLayout& layout,
               const sim::PoseTrajectory& trajectory, const sim::EpisodeResult& result,
               std::ostream& out) {
  out << "task        " << sim::TaskName(spec.task) << " (" << args.scene_path << "), seed "
      << args.seed << ", carrier " << CarrierName(args.carrier) << "\n"
      << "trajectory  " << args.trajectory_path << ": " << trajectory.poses.rows()
      << " samples over " << Readable(trajectory.duration_s) << " s, starts "
      << Readable(StartOffset(layout, trajectory)) << " m from the scene's start\n";
  if (spec.task == sim::Task::kPour) {
    const sim::PourMetrics& pour = result.pour;
    out << "balls       " << pour.balls_total << ": " << pour.balls_in_container
        << " in the container, " << pour.balls_spilled << " spilled, " << pour.balls_in_cup
        << " in the cup\n";
  } else {
    const sim::ReachMetrics& reach = result.reach;
    out << "target      final distance " << Readable(reach.final_target_distance_m)
        << " m to the red cube: " << (reach.reached_target ? "reached" : "not reached") << "\n"
        << "bowl        min distance " << Readable(reach.min_bowl_distance_m)
        << " m to its centre, clearance " << Readable(reach.bowl_clearance_m) << " m\n"
        << "green       closest approach " << Readable(reach.min_green_distance_m)
        << " m: " << (reach.visited_green ? "visited" : "not visited") << "\n";
  }
  double mean_error = 0;
  for (double e : result.tracking_error_m) mean_error += e;
  if (!result.tracking_error_m.empty()) mean_error /= static_cast<double>(result.tracking_error_m.size());
  out << "tracking    max error " << Readable(result.max_tracking_error_m) << " m, mean "
      << Readable(mean_error) << " m"
      << (result.saturated_steps > 0
              ? ", torque limits hit in " + std::to_string(result.saturated_steps) + " steps"
              : std::string())
      << "\n"
      << "timing      " << Readable(result.executed_duration_s) << " s executed for "
      << Readable(result.planned_duration_s) << " s planned, peak effort "
      << Readable(result.peak_effort_ratio) << " of the limit\n"
      << "run         "
      << (result.completed ? std::string("completed") : "stopped: " + result.stop_reason) << "\n"
      << "issues      " << (result.issues.empty() ? "none" : std::to_string(result.issues.size()))
      << "\n";
  for (size_t i = 0; i < result.issues.size() && i < kMaxTextIssues; ++i) {
    out << "  sample " << result.issues[i].sample << ": " << result.issues[i].what << "\n";
  }
  if (result.issues.size() > kMaxTextIssues) {
    out << "  ... and " << result.issues.size() - kMaxTextIssues << " more (see --json)\n";
  }
  out << "time        " << Readable(result.sim_seconds) << " s simulated in "
      << Readable(result.wall_seconds) << " s wall (" << Readable(RealtimeFactor(result))
      << "x real time)\n";
}

// A Validate() message names a struct field; on the command line the user typed an option.
std::string WithOption(const char* option, const std::string& message) {
  return std::string(option) + ": " + message;
}

}  // namespace

std::vector<EpisodeField> EpisodeSummary(const sim::SceneSpec& spec, const sim::SceneLayout& layout,
                                         sim::Carrier carrier,
                                         const sim::PoseTrajectory& trajectory,
                                         const sim::EpisodeResult& result) {
  const auto number = [](double value) -> EpisodeValue {
    if (!std::isfinite(value)) return nullptr;
    return value;
  };
  const auto count = [](auto value) -> EpisodeValue { return static_cast<std::int64_t>(value); };
  std::vector<EpisodeField> fields = {{"task", sim::TaskName(spec.task)},
                                      {"seed", layout.seed},
                                      {"carrier", CarrierName(carrier)},
                                      {"samples", count(trajectory.poses.rows())},
                                      {"duration_s", number(trajectory.duration_s)}};
  if (spec.task == sim::Task::kPour) {
    const sim::PourMetrics& pour = result.pour;
    fields.insert(fields.end(), {{"balls_total", count(pour.balls_total)},
                                 {"balls_in_container", count(pour.balls_in_container)},
                                 {"balls_spilled", count(pour.balls_spilled)},
                                 {"balls_in_cup", count(pour.balls_in_cup)}});
  } else {
    const sim::ReachMetrics& reach = result.reach;
    fields.insert(fields.end(), {{"final_target_distance_m", number(reach.final_target_distance_m)},
                                 {"reached_target", reach.reached_target},
                                 {"min_bowl_distance_m", number(reach.min_bowl_distance_m)},
                                 {"bowl_clearance_m", number(reach.bowl_clearance_m)},
                                 {"min_green_distance_m", number(reach.min_green_distance_m)},
                                 {"visited_green", reach.visited_green}});
  }
  fields.insert(fields.end(), {{"start_offset_m", number(StartOffset(layout, trajectory))},
                               {"max_tracking_error_m", number(result.max_tracking_error_m)},
                               {"saturated_steps", count(result.saturated_steps)},
                               {"peak_effort_ratio", number(result.peak_effort_ratio)},
                               {"planned_duration_s", number(result.planned_duration_s)},
                               {"executed_duration_s", number(result.executed_duration_s)},
                               {"completed", result.completed},
                               {"stop_reason", result.completed ? EpisodeValue(nullptr)
                                                                : EpisodeValue(result.stop_reason)},
                               {"issues", result.issues},
                               {"sim_seconds", number(result.sim_seconds)},
                               {"wall_seconds", number(result.wall_seconds)},
                               {"realtime_factor", number(RealtimeFactor(result))}});
  return fields;
}

std::string FormatEpisodeJson(const sim::SceneSpec& spec, const sim::SceneLayout& layout,
                              sim::Carrier carrier, const sim::PoseTrajectory& trajectory,
                              const sim::EpisodeResult& result) {
  struct Writer {
    std::string* out;
    void operator()(std::nullptr_t) const { *out += "null"; }
    void operator()(bool value) const { *out += value ? "true" : "false"; }
    void operator()(std::int64_t value) const { *out += std::to_string(value); }
    void operator()(std::uint64_t value) const { *out += std::to_string(value); }
    void operator()(double value) const { *out += JsonNumber(value); }
    void operator()(const std::string& value) const { *out += JsonString(value); }
    void operator()(const std::vector<sim::EpisodeIssue>& issues) const {
      *out += '[';
      for (size_t i = 0; i < issues.size(); ++i) {
        *out += (i == 0 ? "{\"sample\":" : ",{\"sample\":") + std::to_string(issues[i].sample) +
                ",\"what\":" + JsonString(issues[i].what) + "}";
      }
      *out += ']';
    }
  };
  std::string json = "{";
  for (const EpisodeField& field : EpisodeSummary(spec, layout, carrier, trajectory, result)) {
    if (json.size() > 1) json += ',';
    json += JsonString(field.key) + ":";
    std::visit(Writer{&json}, field.value);
  }
  return json + "}";
}

SimEpisode RunSimEpisode(const SimArgs& args, const sim::PoseTrajectory* trajectory) {
  sim::EpisodeOptions options;
  options.hold_after_s = args.hold_s;
  options.execution.control.mode = args.controller;
  options.execution.timing = args.execution;
  options.Validate();
  SimEpisode episode;
  episode.spec = robot::LoadSceneConfig(args.scene_path);
  // Read before the scene is built (which takes a while), so a typo fails fast.
  episode.trajectory =
      trajectory != nullptr ? *trajectory : sim::ReadTrajectoryCsv(args.trajectory_path);
  sim::ValidateTrajectory(episode.trajectory);
  episode.layout = sim::SampleLayout(episode.spec, args.seed);
  const sim::Scene scene(episode.spec, episode.layout, args.carrier);
  if (args.video_path.empty()) {
    episode.result = sim::RunEpisode(scene, episode.trajectory, options);
  } else {
    render::EpisodeVideoOptions video;
    video.path = args.video_path;
    video.camera = args.camera;
    video.caption = sim::TaskName(episode.spec.task) + " | seed " + std::to_string(args.seed) +
                    " | " + std::filesystem::path(args.trajectory_path).filename().string();
    video.end_hold_s = 1.0;
    const std::vector<render::Region> regions =
        episode.spec.task == sim::Task::kPour
            ? render::PourRegions(scene, robot::kPourOverContainerRadiusM)
            : render::ReachRegions(scene, robot::kReachBowlClearanceM);
    episode.result = render::RecordEpisode(scene, episode.trajectory, options, video, regions);
  }
  return episode;
}

int RunSim(const SimArgs& args, std::ostream& out, std::ostream& err) {
  sim::EpisodeOptions options;
  options.hold_after_s = args.hold_s;
  try {
    options.Validate();
  } catch (const std::exception& e) {
    return Fail(err, WithOption("--hold", e.what()), kExitUsageError);
  }
  try {
    const SimEpisode episode = RunSimEpisode(args);
    if (args.json) {
      out << FormatEpisodeJson(episode.spec, episode.layout, args.carrier, episode.trajectory,
                               episode.result)
          << "\n";
    } else {
      PrintText(args, episode.spec, episode.layout, episode.trajectory, episode.result, out);
    }
    return kExitSuccess;
  } catch (const std::exception& e) {
    // ConfigError and TrajectoryFormatError carry file:line(:col); MujocoError the scene file.
    return Fail(err, e.what(), kExitInputError);
  }
}

sim::PoseTrajectory DemonstrationOf(const DemoArgs& args) {
  const sim::SceneSpec spec = robot::LoadSceneConfig(args.scene_path);
  const sim::SceneLayout layout = sim::SampleLayout(spec, args.seed);
  sim::DemonstratorOptions options;
  options.pour_style = args.style;
  return sim::ScriptedDemonstration(spec, layout, args.seed, options);
}

int RunDemo(const DemoArgs& args, std::ostream& out, std::ostream& err) {
  if (args.index < 0) {
    return Fail(err, "--index: expected >= 0, got " + std::to_string(args.index), kExitUsageError);
  }
  try {
    const sim::SceneSpec spec = robot::LoadSceneConfig(args.scene_path);
    const sim::PoseTrajectory demo = DemonstrationOf(args);
    sim::WriteTrajectoryCsv(demo, args.out_path);
    out << "wrote " << args.out_path << ": " << sim::TaskName(spec.task) << " demonstration, seed "
        << args.seed;
    if (spec.task == sim::Task::kPour) out << ", style " << StyleName(args.style);
    out << ", " << demo.poses.rows() << " samples over " << Readable(demo.duration_s) << " s\n";
    if (!args.authors_dir.empty()) {
      sim::WriteAuthorsDemo(demo, args.authors_dir, args.index, args.overwrite);
      const std::filesystem::path dir(args.authors_dir);
      const std::string suffix = std::to_string(args.index) + ".txt";
      out << "wrote " << (dir / ("start-state-" + suffix)).string() << " and "
          << (dir / ("rollout-" + suffix)).string() << " (authors' format)\n";
    }
    return kExitSuccess;
  } catch (const std::exception& e) {
    return Fail(err, e.what(), kExitInputError);
  }
}

void AddSimCommands(CLI::App& app, CommandRunner* runner) {
  // ---- sim ----
  auto sim_args = std::make_shared<SimArgs>();
  CLI::App* sim_command = app.add_subcommand(
      "sim",
      "Run a tool trajectory in a pour or reach scene (MuJoCo, PR-2 or floating hands) and print "
      "the task metrics, tracking error, issues and timing.");
  sim_command
      ->add_option("--scene", sim_args->scene_path,
                   "Scene YAML, e.g. scenes/pour.yaml or scenes/reach.yaml.")
      ->required()
      ->type_name("FILE.yaml");
  sim_command
      ->add_option("--trajectory", sim_args->trajectory_path,
                   "Trajectory CSV with the header t,x,y,z,roll,pitch,yaw: left tool poses in the "
                   "torso frame (m, rad), t from 0 evenly spaced; any number of rows >= 2.")
      ->required()
      ->type_name("FILE.csv");
  sim_command->add_option("--video", sim_args->video_path,
                          "Also write an MP4 (H.264) of the episode with the planned and executed "
                          "tool paths, the constraint regions and the counts.")
      ->type_name("FILE.mp4");
  sim_command->add_option("--camera", sim_args->camera, "Camera of the video (overview, head_camera).")
      ->default_str("overview");
  sim_command->add_option("--seed", sim_args->seed, "Seed of the scene layout.")
      ->type_name("S")
      ->default_str("0");
  AddEnumOption(sim_command, "--carrier", &sim_args->carrier, sim::kCarrierNames,
                "What carries the tool: 'pr2' (the left arm through IK and its joint trajectory "
                "controller) or "
                "'floating_hands' (a mocap hand that follows the trajectory exactly).");
  AddEnumOption(
      sim_command, "--controller", &sim_args->controller, sim::kArmControlNames,
      "How the PR-2 arm follows the plan: 'joint_trajectory' (cubic spline through the IK "
      "solutions, inverse-dynamics feed-forward, PID with the real PR-2's gains, torques "
      "within the URDF's effort limits) or 'position_servo' (a simpler executor: a PD servo "
      "to the planned joint positions, no inertial feed-forward; for comparison).");
  AddEnumOption(
      sim_command, "--execution", &sim_args->execution, sim::kTimingNames,
      "How the plan's timing reaches the motors: 'retimed' (the path re-timed within the "
      "arm's velocity and torque limits, never faster than planned, as a real robot stack "
      "does; floating hands run the same timing) or 'as_planned' (the plan's own timing; "
      "torques beyond the limits are clamped and reported).");
  sim_command
      ->add_option("--hold", sim_args->hold_s,
                   "Time the last pose is held before the metrics, s >= 0 (lets flying balls "
                   "land).")
      ->type_name("S")
      ->default_str("1");
  sim_command->add_flag(
      "--json", sim_args->json,
      "Print one JSON object on one line (numbers as the shortest text that reads "
      "back as the same double).");
  sim_command->footer(
      "Example, the round trip with a scripted demonstration:\n"
      "  ltldmp demo --scene scenes/pour.yaml --seed 3 --out demo.csv\n"
      "  ltldmp sim --scene scenes/pour.yaml --seed 3 --trajectory demo.csv\n"
      "\n"
      "Exit status: 0 the episode ran (also when a MuJoCo warning stopped it: 'completed' is "
      "then false with the reason), 1 bad input (scene file, trajectory file), 2 bad command "
      "line.");
  sim_command->callback([sim_args, runner] {
    *runner = [sim_args](std::ostream& out, std::ostream& err) {
      return RunSim(*sim_args, out, err);
    };
  });

  // ---- demo ----
  auto demo_args = std::make_shared<DemoArgs>();
  CLI::App* demo_command = app.add_subcommand(
      "demo",
      "Write the scripted demonstration of a scene (a teleoperator-like tool path at the "
      "scene's sample rate) as a trajectory CSV.");
  demo_command
      ->add_option("--scene", demo_args->scene_path,
                   "Scene YAML, e.g. scenes/pour.yaml or scenes/reach.yaml.")
      ->required()
      ->type_name("FILE.yaml");
  demo_command
      ->add_option("--out", demo_args->out_path,
                   "Output CSV (t,x,y,z,roll,pitch,yaw, torso frame), the input of 'ltldmp sim'.")
      ->required()
      ->type_name("FILE.csv");
  demo_command
      ->add_option("--seed", demo_args->seed, "Seed of the scene layout and of the demonstrator.")
      ->type_name("S")
      ->default_str("0");
  AddEnumOption(
      demo_command, "--style", &demo_args->style, sim::kPourStyleNames,
      "Pour: 'tip_early' tips the cup before it is over the container (balls spill, the "
      "paper's failure case); 'careful' tips only over the container. Ignored for reach.");
  CLI::Option* authors_dir =
      demo_command
          ->add_option("--authors-dir", demo_args->authors_dir,
                       "Also write start-state-<I>.txt and rollout-<I>.txt (the authors' demo "
                       "folder format) into this folder, created if missing.")
          ->type_name("DIR");
  demo_command->add_option("--index", demo_args->index, "Index I of the authors' files, >= 0.")
      ->type_name("I")
      ->default_str("0")
      ->needs(authors_dir);
  demo_command
      ->add_flag("--overwrite", demo_args->overwrite,
                 "Replace start-state-<I>.txt and rollout-<I>.txt if they exist (without it, an "
                 "existing pair is an error).")
      ->needs(authors_dir);
  demo_command->footer(
      "Exit status: 0 written, 1 bad input (scene file, unwritable output), 2 bad command line.");
  demo_command->callback([demo_args, runner] {
    *runner = [demo_args](std::ostream& out, std::ostream& err) {
      return RunDemo(*demo_args, out, err);
    };
  });
}

}  // namespace ltldmp::experiments
