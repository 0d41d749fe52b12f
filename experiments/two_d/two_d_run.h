#pragma once
// One run of the paper's 2-D experiments (section IV-A, Tables I and II): generate the
// task's demonstrations from a seed, train the network in a mode, optionally refine each
// scene's weights with Ceres, and measure imitation and constraint losses on the training
// and test scenes.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "base/name_table.h"
#include "learn/demos/tasks.h"
#include "learn/dmp/dmp.h"
#include "learn/train/refine.h"
#include "learn/train/trainer.h"

namespace ltldmp::experiments {

enum class TwoDMode {
  kUnconstrained,  // imitation only
  kConstrained,    // imitation + eta * constraint on the training inputs
  kAdversarial,    // + adversarial inputs (Algorithm 1)
  kRefined,        // kConstrained, then Ceres refinement of every scene's weights
};

/// The mode names of the two_d kind (files, `ltldmp run --help`, results): the words of the
/// robot kind's modes for the same training. The last two are the names before they were one
/// word per concept, `train` and `refine`: deprecated, still accepted (a file that uses them
/// runs and resumes as before, its results keep the name it gave); NameOf gives the current one.
inline constexpr base::Named<TwoDMode> kTwoDModeNames[] = {
    {"unconstrained", TwoDMode::kUnconstrained}, {"constrained", TwoDMode::kConstrained},
    {"adversarial", TwoDMode::kAdversarial},     {"refined", TwoDMode::kRefined},
    {"train", TwoDMode::kConstrained},           {"refine", TwoDMode::kRefined}};

std::string_view TwoDModeName(TwoDMode mode);

struct TwoDConfig {
  learn::demos::Task task = learn::demos::Task::kAvoid;
  learn::demos::SpecVariant variant = learn::demos::SpecVariant::kPaper;
  TwoDMode mode = TwoDMode::kConstrained;
  int train_count = 1;  // demonstrations to train on (1: one-shot)
  int test_count = 0;   // unseen scenes to test on
  std::uint64_t seed = 0;
  std::vector<int> hidden = {256, 256};
  learn::dmp::DmpOptions dmp;
  learn::train::TrainOptions train;    // its `mode` is set from `mode`
  learn::train::RefineOptions refine;  // eta, gamma, imitation taken from `train`
  // A formula over p, start, goal, o1, o2, o3 to use instead of the task's (e.g. several specs
  // at once, paper Fig. 5); empty: the task's specification in `variant`.
  std::string spec;
  int save_scenes = 0;  // keep the first this many scenes of each set (TwoDResult::saved)
};

// One scene kept for figures: its inputs, the demonstration and the learned motion (after
// refinement in the refine mode), both T x 2.
struct SavedScene {
  std::string set;  // "train" or "test"
  int index = 0;    // within the set
  Eigen::VectorXd inputs;
  Eigen::MatrixXd demonstration, learned;
};

struct TwoDResult {
  std::string spec;
  learn::train::TrainResult training;
  // After training, and after refinement in the refine mode.
  learn::train::SetMetrics train, test;
  int refined_satisfied = 0;  // refine mode: scenes whose refined motion satisfies the spec
  double refine_seconds = 0;
  double seconds = 0;
  std::vector<SavedScene> saved;  // TwoDConfig::save_scenes per set, train first
};

// Progress: (fraction done in [0, 1], short text).
using TwoDProgress = std::function<void(double, const std::string&)>;

TwoDResult RunTwoD(const TwoDConfig& config, const TwoDProgress& progress = {});

// The scene layout of the 2-D tasks: start, goal, o1, o2, o3 (2 values each).
learn::train::InputLayout TwoDLayout();

}  // namespace ltldmp::experiments
