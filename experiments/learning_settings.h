#pragma once
// The settings every learning experiment kind shares (two_d, robot): network, DMP, training,
// adversary and Ceres refinement, as runner settings with their defaults and checks, read into
// learn/'s option structs. One list, so a setting means the same in every kind's YAML.

#include <cstdint>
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

/// Reads them (Settings that hold LearningSettings()). Throws ConfigError for a name that is
/// not in its setting's table.
LearningConfig ReadLearningSettings(const runner::Settings& settings);

/// Range checks of the shared settings (each number has a documented maximum beyond which it
/// can only be a typo) and the enum names; Settings::Reject names the setting.
void ValidateLearningSettings(const runner::Settings& settings);

/// The largest seed a kind accepts: seeds are names of runs, not sizes, so any number a person
/// would write is fine; beyond this it is a typo.
inline constexpr std::int64_t kMaxSeed = 1000000000;

/// How kinds format metric values: 9 significant digits, as printf's "%.9g" in the C locale
/// (base::FormatSignificant), whatever the process's locale.
std::string FormatMetric(double value);

}  // namespace ltldmp::experiments
