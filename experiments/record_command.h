#pragma once
// The `ltldmp record` subcommand: the scripted demonstrations of a scene for a run of seeds,
// each stepped through the scene as the Python environments step it, written as one robomimic
// HDF5 dataset (experiments/episode_recording.h, docs/hdf5.md):
//   ltldmp record --scene scenes/reach.yaml --seed 0 --count 10 --out demos.hdf5
//                 [--carrier pr2|floating_hands] [--style tip_early|careful] [--hold S]
//                 [--camera overview --image-size 84x84] [--valid-fraction F] [--overwrite]
// `ltldmp run` trains on such a file with the robot kind's `demonstrations` setting.

#include <cstdint>
#include <ostream>
#include <string>

#include "experiments/command.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/scene_spec.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments {

struct RecordArgs {
  std::string scene_path;  // scene YAML
  std::string out_path;    // the .hdf5 file
  std::uint64_t seed = 0;  // demo i is the scene and demonstration of seed + i
  int count = 1;           // >= 1
  sim::Carrier carrier = sim::Carrier::kPr2;
  sim::PourStyle style = sim::PourStyle::kTipEarly;
  double hold_s = 1.0;               // the last pose held after the demonstration (s)
  std::string camera;                // non-empty: frames of this camera as obs/<camera>_image
  std::string image_size = "84x84";  // WIDTHxHEIGHT of the frames
  double valid_fraction = 0;         // share of the demos in mask/valid (the last ones)
  bool overwrite = false;            // replace an existing file
};

// Records and writes the dataset. Returns kExitSuccess after writing; kExitUsageError for a bad
// --count, --hold, --image-size or --valid-fraction; kExitInputError for a bad scene file, an
// existing output without --overwrite, or a scene that cannot be reset. Prints one line per demo
// and a "wrote ..." line to `out`; errors to `err` as "error: <message>".
int RunRecord(const RecordArgs& args, std::ostream& out, std::ostream& err);

// Registers `record` on `app` (see AddSimCommands).
void AddRecordCommand(CLI::App& app, CommandRunner* runner);

}  // namespace ltldmp::experiments
