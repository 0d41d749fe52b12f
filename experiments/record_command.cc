#include "experiments/record_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>

#include "base/format_number.h"
#include "base/name_table.h"
#include "base/parse_number.h"
#include "experiments/enum_option.h"
#include "experiments/episode_recording.h"
#include "experiments/robot/scene_config.h"
#include "robomimic/dataset.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/scene.h"

namespace ltldmp::experiments {
namespace {

// "WIDTHxHEIGHT" with both from 1 to 4096; false if it is not that.
bool ParseImageSize(const std::string& text, int* width, int* height) {
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return false;
  std::int64_t w = 0, h = 0;
  if (!base::ParseInteger(text.substr(0, x), 1, 4096, &w).empty() ||
      !base::ParseInteger(text.substr(x + 1), 1, 4096, &h).empty()) {
    return false;
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return true;
}

}  // namespace

int RunRecord(const RecordArgs& args, std::ostream& out, std::ostream& err) {
  if (args.count < 1) {
    return ReportError(err, "--count: expected >= 1, got " + std::to_string(args.count),
                       kExitUsageError);
  }
  // Seeds are stored as int64 attributes (layout_seed).
  constexpr std::uint64_t kSeedLimit = std::numeric_limits<std::int64_t>::max();
  if (args.seed > kSeedLimit - static_cast<std::uint64_t>(args.count)) {
    return ReportError(err, "--seed: seed + count must stay below 2^63", kExitUsageError);
  }
  RecordOptions options;
  options.hold_s = args.hold_s;
  options.camera = args.camera;
  if (!ParseImageSize(args.image_size, &options.image_width, &options.image_height)) {
    return ReportError(
        err, "--image-size: expected WIDTHxHEIGHT (1 to 4096 each), got '" + args.image_size + "'",
        kExitUsageError);
  }
  try {
    options.Validate();
  } catch (const std::exception& e) {
    return ReportError(err, std::string("--hold: ") + e.what(), kExitUsageError);
  }
  robomimic::Dataset dataset;
  try {
    robomimic::SplitTrainValid(args.valid_fraction, &dataset);
  } catch (const std::exception& e) {
    return ReportError(err, std::string("--valid-fraction: ") + e.what(), kExitUsageError);
  }
  try {
    const sim::SceneSpec spec = robot::LoadSceneConfig(args.scene_path);
    // Refused before any episode runs, not after minutes of them.
    if (std::filesystem::exists(args.out_path) && !args.overwrite) {
      throw base::InputError(args.out_path + ": exists; pass --overwrite to replace it");
    }
    sim::DemonstratorOptions demonstrator;
    demonstrator.pour_style = args.style;
    for (int i = 0; i < args.count; ++i) {
      const std::uint64_t seed = args.seed + static_cast<std::uint64_t>(i);
      const sim::SceneLayout layout = sim::SampleLayout(spec, seed);
      const sim::Scene scene(spec, layout, args.carrier);
      if (dataset.env_args.empty()) {
        dataset.env_args = EnvArgsJson(spec, args.scene_path, args.carrier, options, scene);
      }
      const sim::PoseTrajectory demo = sim::ScriptedDemonstration(spec, layout, seed, demonstrator);
      dataset.demos.push_back(RecordTrajectory(scene, demo, options));
      const robomimic::Demo& recorded = dataset.demos.back();
      double total = 0;
      for (double r : recorded.rewards) total += r;
      out << robomimic::DemoName(dataset.demos.size() - 1) << ": seed " << seed << ", "
          << recorded.samples() << " steps, return " << base::FormatSignificant(total, 6) << "\n";
    }
    robomimic::SplitTrainValid(args.valid_fraction, &dataset);
    robomimic::WriteDataset(args.out_path, dataset, args.overwrite);
    out << "wrote " << args.out_path << ": " << dataset.demos.size() << " "
        << sim::TaskName(spec.task) << " demonstrations (" << dataset.train.size() << " train, "
        << dataset.valid.size() << " valid), robomimic HDF5 layout\n";
    return kExitSuccess;
  } catch (const std::exception& e) {
    return ReportError(err, e);
  }
}

void AddRecordCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* command = app.add_subcommand(
      "record",
      "Record the scripted demonstrations of a scene for a run of seeds, stepped through the "
      "scene as ltldmp.sim's environments step it, into one HDF5 file in robomimic's layout "
      "(obs, actions, rewards, dones, simulator states, optional camera frames).");
  command->add_option("--scene", args->scene_path, "Scene YAML, e.g. scenes/reach.yaml.")
      ->required()
      ->type_name("FILE.yaml");
  command->add_option("--out", args->out_path, "The HDF5 file to write (docs/hdf5.md).")
      ->required()
      ->type_name("FILE.hdf5");
  command->add_option("--seed", args->seed, "Seed of the first demo's scene and demonstration.")
      ->type_name("S")
      ->default_str("0");
  command->add_option("--count", args->count, "Demos: seeds S, S+1, ..., S+N-1.")
      ->type_name("N")
      ->default_str("1");
  AddEnumOption(command, "--carrier", &args->carrier, sim::kCarrierNames,
                "What carries the tool: 'pr2' or 'floating_hands'.");
  AddEnumOption(command, "--style", &args->style, sim::kPourStyleNames,
                "Pour: the scripted demonstrator's style ('tip_early' or 'careful').");
  command
      ->add_option("--hold", args->hold_s,
                   "Time the last pose is held after the demonstration, in whole steps (s >= 0).")
      ->type_name("S")
      ->default_str("1");
  command
      ->add_option("--camera", args->camera,
                   "Also record this camera's frames as obs/<camera>_image (overview, "
                   "head_camera with the PR-2).")
      ->type_name("NAME");
  command->add_option("--image-size", args->image_size, "Frame size with --camera.")
      ->type_name("WxH")
      ->default_str("84x84");
  command
      ->add_option("--valid-fraction", args->valid_fraction,
                   "Share of the demos listed in mask/valid (the last ones), in [0, 1); the rest "
                   "are in mask/train.")
      ->type_name("F")
      ->default_str("0");
  command->add_flag("--overwrite", args->overwrite, "Replace the output file if it exists.");
  command->footer(
      "Example:\n"
      "  ltldmp record --scene scenes/reach.yaml --count 10 --out reach.hdf5\n"
      "then train on it: `demonstrations: reach.hdf5` in a robot experiment's settings.\n"
      "\n"
      "Exit status: 0 written, 1 bad input (scene file, existing output, unwritable file), 2 bad "
      "command line.");
  command->callback([args, runner] {
    *runner = [args](std::ostream& out, std::ostream& err) { return RunRecord(*args, out, err); };
  });
}

}  // namespace ltldmp::experiments
