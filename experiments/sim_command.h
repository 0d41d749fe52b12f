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
// the layout's start pose, so it runs as recorded. The episode itself is experiments/
// sim_episode.h's, its JSON experiments/episode_metrics.h's; this file is the command line.

#include <cstdint>
#include <ostream>
#include <string>

#include "experiments/command.h"
#include "experiments/sim_episode.h"
#include "sim/tasks/demonstrator.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments {

// The options of `ltldmp sim`: the episode's, and how to print it.
struct SimArgs : SimEpisodeArgs {
  bool json = false;  // one JSON object on one line instead of text
};

// Runs the episode. Returns kExitSuccess when the episode ran, also when MuJoCo stopped it
// early (then "completed" is false and the stop reason is printed: a result, not a crash);
// kExitUsageError for a bad --hold; kExitInputError for an unreadable or malformed scene file
// ("file:line:col: ..."), an unreadable or malformed trajectory ("file:line: ..."), or a scene
// that cannot be built or settled. Errors are written to `err` as "error: <message>"; never
// throws for bad input.
int RunSim(const SimArgs& args, std::ostream& out, std::ostream& err);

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

// Writes the demonstration. Returns kExitSuccess after writing, kExitUsageError for a negative
// --index, kExitInputError for a bad scene file or a file that cannot be written. Prints one
// "wrote ..." line per file to `out`; errors to `err` as "error: <message>".
int RunDemo(const DemoArgs& args, std::ostream& out, std::ostream& err);

// Registers the `sim` and `demo` subcommands on `app`. When the command line selects one,
// `*runner` is set to run it with the parsed arguments; `runner` must outlive `app`'s parsing.
void AddSimCommands(CLI::App& app, CommandRunner* runner);

}  // namespace ltldmp::experiments
