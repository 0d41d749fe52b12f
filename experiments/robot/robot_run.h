#pragma once
// One PR-2 experiment run (paper section IV-D, Table III, in physics): scenes drawn from a seed,
// the scripted demonstrator's motion in each, a network trained on them (unconstrained,
// constrained, adversarial, or constrained and then refined with Ceres per scene), and the
// learned motion executed in MuJoCo with its physical outcome (balls spilled / poured / left,
// clearance, visit, tracking) and the specification checked on what the robot actually did.
// This file is where learn/ and sim/ meet; neither knows the other.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "base/name_table.h"
#include "experiments/episode_recording.h"
#include "experiments/robot/robot_learning.h"
#include "learn/dmp/dmp.h"
#include "learn/train/refine.h"
#include "learn/train/trainer.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::experiments::robot {

enum class RobotMode {
  kDemo,           // execute the scripted demonstration itself (no learning)
  kUnconstrained,  // imitation only
  kConstrained,    // imitation + eta * constraint on the training scenes
  kAdversarial,    // + adversarial inputs (Algorithm 1)
  kRefined,        // kConstrained, then Ceres refinement of the executed scene's weights
};

/// The mode names of the robot kind (files, `ltldmp run --help`, results, video captions).
inline constexpr base::Named<RobotMode> kRobotModeNames[] = {
    {"demo", RobotMode::kDemo},
    {"unconstrained", RobotMode::kUnconstrained},
    {"constrained", RobotMode::kConstrained},
    {"adversarial", RobotMode::kAdversarial},
    {"refined", RobotMode::kRefined}};

std::string RobotModeName(RobotMode mode);
/// Throws base::InputError listing the modes.
RobotMode ParseRobotMode(const std::string& name);

struct RobotConfig {
  sim::SceneSpec scene;  // task, sizes, placement ranges (scenes/<task>.yaml)
  sim::Carrier carrier = sim::Carrier::kPr2;
  RobotMode mode = RobotMode::kConstrained;
  std::uint64_t seed = 0;
  // Scenes to train on (1: one-shot on the seed's scene) and unseen scenes to execute (0:
  // execute the training scene, as Table III does).
  int train_scenes = 1;
  int test_scenes = 0;
  // Non-empty: the first train_scenes of these (an HDF5 file's, DemonstrationsOf) are the
  // training scenes, each in the layout it was recorded in, instead of the scripted
  // demonstrations of layouts drawn from the seed.
  std::vector<DatasetDemonstration> demonstrations;
  std::string spec;  // empty: DefaultSpec(task)
  // Object positions from the PR-2's head camera (colour + depth, camera_inputs.h) instead of
  // the simulator's ground truth, as the paper took them from the real robot's RGB-D camera.
  bool camera_inputs = false;
  // Non-empty: record every executed scene as an MP4 into this folder (episode.mp4, or
  // episode-<i>.mp4 for several), seen from `video_camera`.
  std::string video_dir;
  std::string video_camera = "overview";
  std::vector<int> hidden = {256, 256};
  learn::dmp::DmpOptions dmp;          // samples must equal scene.episode_samples
  learn::train::TrainOptions train;    // mode set from `mode`
  learn::train::RefineOptions refine;  // eta, gamma, imitation taken from `train`
  sim::DemonstratorOptions demonstrator;
  sim::EpisodeOptions episode;
};

/// What one executed scene gave.
struct ExecutedScene {
  std::uint64_t layout_seed = 0;
  sim::PoseTrajectory demonstration, planned;  // torso-frame poses (rad)
  double imitation = 0;          // planned vs demonstration, learned space (paper Ld)
  double constraint_soft = 0;    // planned, soft (paper Lc)
  double constraint_exact = 0;   // planned, exact
  bool satisfied = false;        // planned
  double perception_error_m = 0;  // camera inputs: largest object position error, else 0
  double executed_exact = 0;     // the executed tool path, exact
  bool executed_satisfied = false;
  sim::EpisodeResult episode;
};

struct RobotResult {
  std::string spec;
  learn::train::TrainResult training;  // empty log in the demo mode
  std::vector<ExecutedScene> executed;
  double refine_seconds = 0;
  double seconds = 0;
  std::string failure;  // training failed (non-finite numbers); nothing was executed
};

using RobotProgress = std::function<void(double fraction, const std::string& text)>;

/// Runs one configuration. Throws base::InputError for bad settings; training failures and
/// simulation problems are results (RobotResult::failure, EpisodeResult::issues).
RobotResult RunRobot(const RobotConfig& config, const RobotProgress& progress = {});

/// The objects of a scene layout as network inputs (torso frame, ObjectNames order).
std::vector<std::pair<std::string, Eigen::Vector3d>> SceneObjects(RobotTask task,
                                                                  const sim::SceneLayout& layout);

}  // namespace ltldmp::experiments::robot
