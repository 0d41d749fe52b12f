#include "experiments/learning_settings.h"

#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>

#include "base/parse_number.h"

namespace ltldmp::experiments {
namespace {

using runner::SettingType;

std::vector<int> ParseWidths(const runner::Settings& settings, const std::string& name) {
  std::vector<int> widths;
  std::stringstream stream(settings.GetString(name));
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::int64_t width = 0;
    if (!base::ParseInteger(base::TrimBlanks(item), 1, std::numeric_limits<int>::max(), &width)
             .empty()) {
      settings.Reject(name, "a comma-separated list of layer widths >= 1 such as 256,256");
    }
    widths.push_back(static_cast<int>(width));
  }
  return widths;
}

}  // namespace

std::string FormatMetric(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

std::vector<runner::SettingSpec> LearningSettings() {
  return {
      {"epochs", SettingType::kInt, "200", "training epochs", {}},
      {"batch_size", SettingType::kInt, "32", "minibatch size", {}},
      {"learning_rate", SettingType::kDouble, "0.001", "Adam learning rate", {}},
      {"eta", SettingType::kDouble, "1", "weight of the constraint loss (eq. 10)", {}},
      {"imitation", SettingType::kString, "squared",
       "imitation loss: squared (paper eq. 4) or mean_distance (authors' code)",
       {"squared", "mean_distance"}},
      {"gamma", SettingType::kDouble, "0.005", "soft max/min temperature", {}},
      {"soft", SettingType::kString, "mean", "soft max normalisation", {"mean", "sum"}},
      {"zeta", SettingType::kDouble, "1", "loss of a violated != and of ties in < >", {}},
      {"false_loss", SettingType::kDouble, "1", "loss of false / empty minimum", {}},
      {"epsilon", SettingType::kDouble, "0.01", "adversary: L-infinity radius", {}},
      {"iterations", SettingType::kInt, "10", "adversary: projected gradient steps", {}},
      {"adversary", SettingType::kString, "pgd",
       "adversary: pgd (gradient steps on the negated spec, Algorithm 1), ascent (gradient "
       "steps up the spec's own loss) or random (authors' code: one uniform draw)",
       {"pgd", "ascent", "random"}},
      {"hidden", SettingType::kString, "256,256", "hidden layer widths (authors' code: 1024)", {}},
      {"dmp_form", SettingType::kString, "modified", "DMP formulation",
       {"modified", "ijspeert"}},
      {"basis", SettingType::kInt, "30", "DMP basis functions", {}},
      {"log_every", SettingType::kInt, "1", "epochs between logged evaluations", {}},
      {"refine_eta", SettingType::kDouble, "1", "refine: initial eta", {}},
      {"refine_gradient", SettingType::kString, "autodiff",
       "refine: Ceres Jets (autodiff) or the analytic adjoint", {"autodiff", "adjoint"}},
      {"refine_margin", SettingType::kDouble, "0.0001", "refine: robustness margin", {}},
      {"refine_iterations", SettingType::kInt, "300", "refine: L-BFGS iterations per round", {}},
  };
}

LearningConfig ReadLearningSettings(const runner::Settings& s) {
  LearningConfig config;
  config.hidden = ParseWidths(s, "hidden");
  config.dmp.basis = static_cast<int>(s.GetInt("basis"));
  config.dmp.form = s.GetString("dmp_form") == "ijspeert" ? learn::dmp::DmpForm::kIjspeert
                                                          : learn::dmp::DmpForm::kModified;
  learn::train::TrainOptions& train = config.train;
  train.epochs = static_cast<int>(s.GetInt("epochs"));
  train.batch_size = static_cast<int>(s.GetInt("batch_size"));
  train.learning_rate = s.GetDouble("learning_rate");
  train.eta = s.GetDouble("eta");
  train.imitation = s.GetString("imitation") == "mean_distance"
                        ? learn::train::ImitationLoss::kMeanDistance
                        : learn::train::ImitationLoss::kSquared;
  train.ltl.gamma = s.GetDouble("gamma");
  train.ltl.normalization = s.GetString("soft") == "sum" ? learn::ltl::SoftNormalization::kSum
                                                         : learn::ltl::SoftNormalization::kMean;
  train.ltl.zeta = s.GetDouble("zeta");
  train.ltl.false_loss = s.GetDouble("false_loss");
  train.epsilon = s.GetDouble("epsilon");
  train.iterations = static_cast<int>(s.GetInt("iterations"));
  const std::string adversary = s.GetString("adversary");
  train.adversary = adversary == "random"   ? learn::train::Adversary::kRandomSample
                    : adversary == "ascent" ? learn::train::Adversary::kConstraintAscent
                                            : learn::train::Adversary::kProjectedGradient;
  train.log_every = static_cast<int>(s.GetInt("log_every"));
  learn::train::RefineOptions& refine = config.refine;
  refine.eta = s.GetDouble("refine_eta");
  refine.gradient = s.GetString("refine_gradient") == "adjoint"
                        ? learn::train::RefineGradient::kAdjoint
                        : learn::train::RefineGradient::kAutodiff;
  refine.margin = s.GetDouble("refine_margin");
  refine.max_iterations = static_cast<int>(s.GetInt("refine_iterations"));
  return config;
}

void ValidateLearningSettings(const runner::Settings& s) {
  auto at_least = [&](const char* name, std::int64_t minimum) {
    if (s.GetInt(name) < minimum) s.Reject(name, "an integer >= " + std::to_string(minimum));
  };
  at_least("epochs", 1);
  at_least("batch_size", 1);
  at_least("iterations", 1);
  at_least("log_every", 1);
  at_least("basis", 2);
  at_least("refine_iterations", 1);
  auto positive = [&](const char* name, bool allow_zero) {
    const double value = s.GetDouble(name);
    if (!(allow_zero ? value >= 0 : value > 0)) {
      s.Reject(name, allow_zero ? "a number >= 0" : "a number > 0");
    }
  };
  positive("learning_rate", false);
  positive("eta", true);
  positive("gamma", true);
  positive("zeta", false);
  positive("false_loss", false);
  positive("epsilon", true);
  positive("refine_eta", true);
  positive("refine_margin", true);
  ParseWidths(s, "hidden");
}

}  // namespace ltldmp::experiments
