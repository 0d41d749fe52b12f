#pragma once
// The settings every learning experiment kind shares (two_d, robot): network, DMP, training,
// adversary and Ceres refinement, as runner settings with their defaults and checks, read into
// learn/'s option structs. One list, so a setting means the same in every kind's YAML.

#include <string>
#include <vector>

#include "experiments/runner/settings.h"
#include "learn/dmp/dmp.h"
#include "learn/train/refine.h"
#include "learn/train/trainer.h"

namespace ltldmp::experiments {

struct LearningConfig {
  std::vector<int> hidden = {256, 256};
  learn::dmp::DmpOptions dmp;
  learn::train::TrainOptions train;
  learn::train::RefineOptions refine;
};

/// The shared settings (epochs, batch_size, learning_rate, eta, imitation, gamma, soft, zeta,
/// false_loss, epsilon, iterations, adversary, hidden, dmp_form, basis, log_every, refine_eta,
/// refine_gradient, refine_margin, refine_iterations) with the defaults of the paper.
std::vector<runner::SettingSpec> LearningSettings();

/// Reads them (Settings that hold LearningSettings()).
LearningConfig ReadLearningSettings(const runner::Settings& settings);

/// Range checks of the shared settings; Settings::Reject names the setting.
void ValidateLearningSettings(const runner::Settings& settings);

/// "%.9g": how kinds format metric values.
std::string FormatMetric(double value);

}  // namespace ltldmp::experiments
