#include "experiments/sim_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <utility>

#include "base/demo_folder.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "base/name_table.h"
#include "experiments/enum_option.h"
#include "experiments/episode_metrics.h"
#include "experiments/robot/scene_config.h"
#include "sim/tasks/trajectory_io.h"

namespace ltldmp::experiments {
namespace {

// Issues listed in the text output; the JSON lists all of them.
constexpr size_t kMaxTextIssues = 10;

// Four significant digits: enough to read, metrics differ in the first two.
std::string Readable(double value) { return base::FormatSignificant(value, 4); }

// A number of the episode's summary (episode_metrics.h), so the text shows what the JSON does.
double Metric(const JsonObject& summary, std::string_view key) {
  for (const auto& [name, value] : summary) {
    if (name == key) return NumberOf(value);
  }
  return std::nan("");
}

void PrintText(const SimArgs& args, const SimEpisode& episode, std::ostream& out) {
  const sim::EpisodeResult& result = episode.result;
  EpisodeRecord record;
  record.result = &result;
  record.spec = &episode.spec;
  record.layout = &episode.layout;
  record.trajectory = &episode.trajectory;
  record.carrier = args.carrier;
  const JsonObject summary = EpisodeSummary(record);
  const sim::SceneSpec& spec = episode.spec;
  out << "task        " << sim::TaskName(spec.task) << " (" << args.scene_path << "), seed "
      << args.seed << ", carrier " << base::NameOf(sim::kCarrierNames, args.carrier) << "\n"
      << "trajectory  " << args.trajectory_path << ": " << episode.trajectory.poses.rows()
      << " samples over " << Readable(episode.trajectory.duration_s) << " s, starts "
      << Readable(Metric(summary, "start_offset_m")) << " m from the scene's start\n";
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
  const double mean_error = NumberOf(EpisodeColumn("tracking_error_mean_m").read(record));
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
      << Readable(result.wall_seconds) << " s wall (" << Readable(Metric(summary, "realtime_factor"))
      << "x real time)\n";
}

// A Validate() message names a struct field; on the command line the user typed an option.
std::string WithOption(const char* option, const std::string& message) {
  return std::string(option) + ": " + message;
}

}  // namespace

int RunSim(const SimArgs& args, std::ostream& out, std::ostream& err) {
  sim::EpisodeOptions options;
  options.hold_after_s = args.hold_s;
  try {
    options.Validate();
  } catch (const std::exception& e) {
    return ReportError(err, WithOption("--hold", e.what()), kExitUsageError);
  }
  try {
    const SimEpisode episode = RunSimEpisode(args);
    if (args.json) {
      out << FormatEpisodeJson(episode.spec, episode.layout, args.carrier, episode.trajectory,
                               episode.result)
          << "\n";
    } else {
      PrintText(args, episode, out);
    }
    return kExitSuccess;
  } catch (const std::exception& e) {
    // ConfigError and TrajectoryFormatError carry file:line(:col); MujocoError the scene file.
    return ReportError(err, e);
  }
}

int RunDemo(const DemoArgs& args, std::ostream& out, std::ostream& err) {
  if (args.index < 0) {
    return ReportError(err, "--index: expected >= 0, got " + std::to_string(args.index),
                       kExitUsageError);
  }
  try {
    const sim::SceneSpec spec = robot::LoadSceneConfig(args.scene_path);
    const sim::PoseTrajectory demo = DemonstrationOf(args.scene_path, args.seed, args.style);
    // The authors' pair first: if it is refused (it exists, no --overwrite), nothing is written.
    if (!args.authors_dir.empty()) {
      sim::WriteAuthorsDemo(demo, args.authors_dir, args.index, args.overwrite);
    }
    sim::WriteTrajectoryCsv(demo, args.out_path);
    out << "wrote " << args.out_path << ": " << sim::TaskName(spec.task) << " demonstration, seed "
        << args.seed;
    if (spec.task == sim::Task::kPour) {
      out << ", style " << base::NameOf(sim::kPourStyleNames, args.style);
    }
    out << ", " << demo.poses.rows() << " samples over " << Readable(demo.duration_s) << " s\n";
    if (!args.authors_dir.empty()) {
      const std::filesystem::path dir(args.authors_dir);
      out << "wrote " << (dir / base::DemoStartStateName(static_cast<size_t>(args.index))).string()
          << " and " << (dir / base::DemoRolloutName(static_cast<size_t>(args.index))).string()
          << " (authors' format)\n";
    }
    return kExitSuccess;
  } catch (const std::exception& e) {
    return ReportError(err, e);
  }
}

namespace {

void AddSimCommand(CLI::App& app, CommandRunner* runner) {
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

}

void AddDemoCommand(CLI::App& app, CommandRunner* runner) {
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

}  // namespace

void AddSimCommands(CLI::App& app, CommandRunner* runner) {
  AddSimCommand(app, runner);
  AddDemoCommand(app, runner);
}

}  // namespace ltldmp::experiments
