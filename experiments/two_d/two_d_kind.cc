#include "experiments/two_d/two_d_kind.h"

#include <cstdio>
#include <sstream>

#include "experiments/two_d/two_d_run.h"

namespace ltldmp::experiments {
namespace {

using runner::SettingType;

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

std::vector<int> ParseWidths(const runner::Settings& settings, const std::string& name) {
  std::vector<int> widths;
  std::stringstream stream(settings.GetString(name));
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      size_t used = 0;
      const int width = std::stoi(item, &used);
      if (used != item.size() || width < 1) throw std::invalid_argument("bad width");
      widths.push_back(width);
    } catch (const std::exception&) {
      settings.Reject(name, "a comma-separated list of layer widths >= 1 such as 256,256");
    }
  }
  return widths;
}

TwoDConfig ToConfig(const runner::Settings& s) {
  TwoDConfig config;
  config.task = learn::demos::ParseTask(s.GetString("task"));
  config.variant = learn::demos::ParseSpecVariant(s.GetString("spec_variant"));
  config.mode = ParseTwoDMode(s.GetString("mode"));
  config.train_count = static_cast<int>(s.GetInt("train_count"));
  config.test_count = static_cast<int>(s.GetInt("test_count"));
  config.seed = static_cast<std::uint64_t>(s.GetInt("seed"));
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
  train.adversary = s.GetString("adversary") == "random"
                        ? learn::train::Adversary::kRandomSample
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

void Validate(const runner::Settings& s) {
  auto at_least = [&](const char* name, std::int64_t minimum) {
    if (s.GetInt(name) < minimum) {
      s.Reject(name, "an integer >= " + std::to_string(minimum));
    }
  };
  at_least("train_count", 1);
  at_least("test_count", 0);
  at_least("seed", 0);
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

void AddMetrics(const char* prefix, const learn::train::SetMetrics& m,
                std::vector<std::pair<std::string, std::string>>* out) {
  const std::string p = prefix;
  out->push_back({p + "_imitation", Format(m.imitation)});
  out->push_back({p + "_constraint_soft", Format(m.constraint_soft)});
  out->push_back({p + "_constraint_exact", Format(m.constraint_exact)});
  out->push_back({p + "_satisfied", Format(m.satisfied)});
}

runner::RunOutput Run(const runner::Settings& settings, const runner::RunContext& context) {
  const TwoDConfig config = ToConfig(settings);
  const TwoDResult result = RunTwoD(config, [&](double fraction, const std::string& text) {
    context.ReportProgress(fraction, text);
  });
  runner::RunOutput output;
  AddMetrics("train", result.train, &output.metrics);
  AddMetrics("test", result.test, &output.metrics);
  output.metrics.push_back({"refined_satisfied", std::to_string(result.refined_satisfied)});
  output.metrics.push_back({"train_seconds", Format(result.training.seconds)});
  output.metrics.push_back({"refine_seconds", Format(result.refine_seconds)});
  output.log_header = {"epoch",
                       "train_imitation", "train_constraint_soft", "train_constraint_exact",
                       "train_satisfied",
                       "test_imitation", "test_constraint_soft", "test_constraint_exact",
                       "test_satisfied", "seconds"};
  for (const learn::train::EpochLog& entry : result.training.log) {
    output.log_rows.push_back({std::to_string(entry.epoch),
                               Format(entry.train.imitation), Format(entry.train.constraint_soft),
                               Format(entry.train.constraint_exact), Format(entry.train.satisfied),
                               Format(entry.test.imitation), Format(entry.test.constraint_soft),
                               Format(entry.test.constraint_exact), Format(entry.test.satisfied),
                               Format(entry.seconds)});
  }
  output.failure = result.training.failure;
  return output;
}

}  // namespace

runner::ExperimentKind TwoDKind() {
  runner::ExperimentKind kind;
  kind.name = "two_d";
  kind.help =
      "The paper's 2-D experiments (section IV-A): generate demonstrations of a task from the "
      "seed, train the network (unconstrained, train = constrained on the training inputs, "
      "adversarial, or refine = constrained then Ceres refinement of each scene), and report "
      "imitation and constraint losses (soft with the given gamma, exact, share satisfied) on "
      "the training and test scenes.";
  kind.settings = {
      {"task", SettingType::kString, "avoid", "2-D task", {"avoid", "patrol", "steady", "slow"}},
      {"mode", SettingType::kString, "train", "training mode",
       {"unconstrained", "train", "adversarial", "refine"}},
      {"spec_variant", SettingType::kString, "paper",
       "the paper's formulas or the authors' code's (avoid: distance > 0.1; slow: < 0.01)",
       {"paper", "authors"}},
      {"seed", SettingType::kInt, "0", "seed of the data, the initialisation and training", {}},
      {"train_count", SettingType::kInt, "1", "training demonstrations (1: one-shot)", {}},
      {"test_count", SettingType::kInt, "0", "unseen test scenes", {}},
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
       "adversary: pgd (real gradient steps) or random (authors' code: one uniform draw)",
       {"pgd", "random"}},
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
  kind.metrics = {"train_imitation", "train_constraint_soft", "train_constraint_exact",
                  "train_satisfied", "test_imitation", "test_constraint_soft",
                  "test_constraint_exact", "test_satisfied", "refined_satisfied",
                  "train_seconds", "refine_seconds"};
  kind.run = Run;
  kind.validate = Validate;
  return kind;
}

}  // namespace ltldmp::experiments
