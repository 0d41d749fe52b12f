#pragma once
// The simulator subcommands of the `ltldmp` command line:
//   ltldmp sim  --scene scenes/pour.yaml --trajectory FILE.csv [--seed S]
//               [--carrier pr2|floating_hands] [--hold S] [--json]
//     runs one episode of a tool trajectory (sim/tasks/trajectory_io.h CSV, torso frame) in the
//     scene drawn from the seed and prints the task metrics, tracking error, issues and timing,
//     as a text block or as one line of JSON;
//   ltldmp demo --scene scenes/pour.yaml --out FILE.csv [--seed S] [--style tip_early|careful]
//               [--authors-dir DIR --index I [--overwrite]]
//     writes the scripted demonstration of the seed's scene (sim/tasks/demonstrator.h) as CSV,
//     and in the authors' demo folder format when asked (an existing pair I is replaced only
//     with --overwrite).
// `demo` then `sim` with the same scene and seed is the round trip: the demonstration starts at
// the layout's start pose, so it runs as recorded.

#include <cstdint>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "experiments/command.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments {

struct SimArgs {
  std::string scene_path;       // scene YAML (experiments/robot/scene_config.h)
  std::string trajectory_path;  // trajectory CSV `t,x,y,z,roll,pitch,yaw`; any T >= 2 samples,
                                // the duration is the last t
  std::uint64_t seed = 0;       // layout seed (sim::SampleLayout)
  sim::Carrier carrier = sim::Carrier::kPr2;
  sim::Timing execution = sim::Timing::kRetimed;  // retimed within the arm's limits or as planned
  sim::ArmControl controller = sim::ArmControl::kJointTrajectory;  // how the PR-2 arm follows
  double hold_s = 1.0;  // time the last pose is held before the metrics (s, >= 0)
  bool json = false;    // one JSON object on one line instead of text
  std::string video_path;             // non-empty: also write an MP4 of the episode
  std::string camera = "overview";    // the video's camera
};

// What `ltldmp sim` ran: the scene file's spec, the seed's layout, the trajectory and the result.
struct SimEpisode {
  sim::SceneSpec spec;
  sim::SceneLayout layout;
  sim::PoseTrajectory trajectory;
  sim::EpisodeResult result;
};

// The episode of `ltldmp sim` (and its video when args.video_path is set), shared by RunSim and
// the Python package. `trajectory`, if given, is run instead of the file args.trajectory_path
// (whose file name then only appears in the video's caption). Throws for bad input:
// std::invalid_argument for bad options, runner::ConfigError for the scene file,
// sim::TrajectoryFormatError for the trajectory file, sim::MujocoError for a scene that cannot
// be built or settled, std::runtime_error if the video cannot be written.
SimEpisode RunSimEpisode(const SimArgs& args, const sim::PoseTrajectory* trajectory = nullptr);

// Runs the episode. Returns kExitSuccess when the episode ran, also when MuJoCo stopped it
// early (then "completed" is false and the stop reason is printed: a result, not a crash);
// kExitUsageError for a bad --hold; kExitInputError for an unreadable or malformed scene file
// ("file:line:col: ..."), an unreadable or malformed trajectory ("file:line: ..."), or a scene
// that cannot be built or settled. Errors are written to `err` as "error: <message>"; never
// throws for bad input.
int RunSim(const SimArgs& args, std::ostream& out, std::ostream& err);

// One entry of an episode's summary: null (a number that is not finite, JSON having none, or
// the stop_reason of a completed run), a Boolean, a count, the seed, a number, a string, or the
// issue list.
using EpisodeValue = std::variant<std::nullptr_t, bool, std::int64_t, std::uint64_t, double,
                                  std::string, std::vector<sim::EpisodeIssue>>;
struct EpisodeField {
  std::string key;
  EpisodeValue value;
};

// What `ltldmp sim --json` prints and ltldmp.sim.run_episode returns, as values, in this order:
//   task, seed, carrier, samples, duration_s,
//   pour:  balls_total, balls_in_container, balls_spilled, balls_in_cup
//   reach: final_target_distance_m, reached_target, min_bowl_distance_m, bowl_clearance_m,
//          min_green_distance_m, visited_green
//   start_offset_m, max_tracking_error_m, saturated_steps, completed, stop_reason (null when
//   completed), issues, sim_seconds, wall_seconds, realtime_factor.
// Only wall_seconds and realtime_factor depend on the wall clock. `start_offset_m` is the
// distance (m) from the trajectory's first position to the layout's start position.
std::vector<EpisodeField> EpisodeSummary(const sim::SceneSpec& spec, const sim::SceneLayout& layout,
                                         sim::Carrier carrier,
                                         const sim::PoseTrajectory& trajectory,
                                         const sim::EpisodeResult& result);

// The --json output of `sim`: EpisodeSummary as one object on one line, issues as
// [{"sample":I,"what":TEXT}, ...]. Numbers are the shortest text that reads back as the same
// double (experiments/json_output.h), whatever the process's locale.
std::string FormatEpisodeJson(const sim::SceneSpec& spec, const sim::SceneLayout& layout,
                              sim::Carrier carrier, const sim::PoseTrajectory& trajectory,
                              const sim::EpisodeResult& result);

struct DemoArgs {
  std::string scene_path;  // scene YAML
  std::string out_path;    // CSV written here (parent folder must exist)
  std::uint64_t seed = 0;  // layout and demonstrator seed
  sim::PourStyle style = sim::PourStyle::kTipEarly;
  std::string authors_dir;  // when not empty, also write start-state-<index>.txt and
                            // rollout-<index>.txt here (created if missing)
  int index = 0;            // >= 0
  bool overwrite = false;   // replace an existing pair <index> of authors_dir (else an error)
};

// The scripted demonstration `ltldmp demo` writes (scene file, seed and style of `args`).
// Throws runner::ConfigError for a bad scene file.
sim::PoseTrajectory DemonstrationOf(const DemoArgs& args);

// Writes the demonstration. Returns kExitSuccess after writing, kExitUsageError for a negative
// --index, kExitInputError for a bad scene file or a file that cannot be written. Prints one
// "wrote ..." line per file to `out`; errors to `err` as "error: <message>".
int RunDemo(const DemoArgs& args, std::ostream& out, std::ostream& err);

// Registers the `sim` and `demo` subcommands on `app`. When the command line selects one,
// `*runner` is set to run it with the parsed arguments; `runner` must outlive `app`'s parsing.
void AddSimCommands(CLI::App& app, CommandRunner* runner);

}  // namespace ltldmp::experiments
