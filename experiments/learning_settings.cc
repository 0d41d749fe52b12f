#include "experiments/learning_settings.h"

#include <cstdint>
#include <limits>
#include <sstream>

#include "base/format_number.h"
#include "base/parse_number.h"

namespace ltldmp::experiments {
namespace {

using runner::IntegerRange;
using runner::Named;
using runner::NamesOf;
using runner::NumberRange;
using runner::SettingType;

// The name tables of the enum settings, next to their enums in learn/.
constexpr const auto& kImitationLosses = learn::train::kImitationLossNames;
constexpr const auto& kSoftNormalizations = learn::ltl::kSoftNormalizationNames;
constexpr const auto& kAdversaries = learn::train::kAdversaryNames;
constexpr const auto& kDmpForms = learn::dmp::kDmpFormNames;
constexpr const auto& kRefineGradients = learn::train::kRefineGradientNames;
constexpr const auto& kSemantics = learn::ltl::kSemanticsNames;

// The ranges of the number settings. The maxima are where a larger value can only be a typo
// (epochs: 99999999999999 runs until killed): 10 to 100 times the largest value the committed
// experiment files use (epochs 300, batch_size 32, iterations 10, basis 30, log_every 50,
// refine_iterations 300, learning_rate 0.001, eta 1, gamma 0.005, epsilon 0.01,
// refine_margin 0.01), rounded to a number that is easy to remember.
const IntegerRange kEpochs{1, 10000};
const IntegerRange kBatchSize{1, 1000};
const IntegerRange kIterations{1, 1000};
const IntegerRange kBasis{2, 1000};
const IntegerRange kLogEvery{1, 10000};
const IntegerRange kRefineIterations{1, 10000};
const NumberRange kLearningRate{0, 1, /*exclude_minimum=*/true};
const NumberRange kWeight{0, 100};                                    // eta, refine_eta
const NumberRange kPositiveWeight{0, 100, /*exclude_minimum=*/true};  // zeta, false_loss
const NumberRange kGamma{0, 1};
const NumberRange kEpsilon{0, 1};  // the inputs are positions of about unit size
const NumberRange kRefineMargin{0, 1};
const NumberRange kMargin{0, 1};  // the training margin, in the robustness' units
const NumberRange kTemperature{0, 1, /*exclude_minimum=*/true};
const NumberRange kAgmScale{0, 100, /*exclude_minimum=*/true};
const NumberRange kDgmsrEps{0, 1, /*exclude_minimum=*/true};
const IntegerRange kDgmsrP{1, 64};

// Bounds of the hidden layers: the paper's networks are 2 x 256; wider or deeper ones than these
// can only be a typo (a 10^8-wide layer would try to allocate terabytes).
constexpr std::int64_t kMaxHiddenWidth = 16384;
constexpr size_t kMaxHiddenLayers = 16;

std::vector<int> ParseWidths(const runner::Settings& settings, const std::string& name) {
  std::vector<int> widths;
  std::stringstream stream(settings.GetString(name));
  std::string item;
  const std::string expected = "a comma-separated list of at most " +
                               std::to_string(kMaxHiddenLayers) + " layer widths from 1 to " +
                               std::to_string(kMaxHiddenWidth) + " such as 256,256";
  while (std::getline(stream, item, ',')) {
    std::int64_t width = 0;
    if (!base::ParseInteger(base::TrimBlanks(item), 1, kMaxHiddenWidth, &width).empty() ||
        widths.size() == kMaxHiddenLayers) {
      settings.Reject(name, expected);
    }
    widths.push_back(static_cast<int>(width));
  }
  return widths;
}

}  // namespace

std::string FormatMetric(double value) { return base::FormatSignificant(value, 9); }

std::vector<runner::SettingSpec> LearningSettings() {
  return {
      {"epochs", SettingType::kInt, "200", "training epochs", {}},
      {"batch_size", SettingType::kInt, "32", "minibatch size", {}},
      {"learning_rate", SettingType::kDouble, "0.001", "Adam learning rate", {}},
      {"eta", SettingType::kDouble, "1", "weight of the constraint loss (eq. 10)", {}},
      {"imitation", SettingType::kString, "squared",
       "imitation loss: squared (paper eq. 4) or mean_distance (authors' code)",
       NamesOf(kImitationLosses)},
      {"gamma", SettingType::kDouble, "0.005", "soft max/min temperature", {}},
      {"soft", SettingType::kString, "mean", "soft max normalisation",
       NamesOf(kSoftNormalizations)},
      {"zeta", SettingType::kDouble, "1", "loss of a violated != and of ties in < >", {}},
      {"false_loss", SettingType::kDouble, "1", "loss of false / empty minimum", {}},
      {"semantics", SettingType::kString, "loss",
       "constraint semantics: loss (the paper's) or a signed robustness (classical, lse, agm, "
       "dgmsr, cumulative) trained through max(0, margin - robustness)",
       NamesOf(kSemantics)},
      {"margin",
       SettingType::kDouble,
       "0",
       "training: robustness margin (loss: orders must hold by it; signed: the hinge's)",
       {}},
      {"temperature", SettingType::kDouble, "0.005", "lse: log-sum-exp temperature", {}},
      {"agm_scale", SettingType::kDouble, "1", "agm: atoms enter as clamp(r / scale, -1, 1)", {}},
      {"dgmsr_eps", SettingType::kDouble, "1e-08", "dgmsr: eps", {}},
      {"dgmsr_p", SettingType::kInt, "2", "dgmsr: p", {}},
      {"dgmsr_weight", SettingType::kDouble, "1", "dgmsr: weight of every argument", {}},
      {"epsilon", SettingType::kDouble, "0.01", "adversary: L-infinity radius", {}},
      {"iterations", SettingType::kInt, "10", "adversary: projected gradient steps", {}},
      {"adversary", SettingType::kString, "pgd",
       "adversary: pgd (gradient steps on the negated spec, Algorithm 1), ascent (gradient "
       "steps up the spec's own loss) or random (authors' code: one uniform draw)",
       NamesOf(kAdversaries)},
      {"hidden", SettingType::kString, "256,256", "hidden layer widths (authors' code: 1024)", {}},
      {"dmp_form", SettingType::kString, "modified", "DMP formulation", NamesOf(kDmpForms)},
      {"basis", SettingType::kInt, "30", "DMP basis functions", {}},
      {"log_every", SettingType::kInt, "1", "epochs between logged evaluations", {}},
      {"refine_eta", SettingType::kDouble, "1", "refine: initial eta", {}},
      {"refine_gradient", SettingType::kString, "autodiff",
       "refine: Ceres Jets (autodiff) or the analytic adjoint", NamesOf(kRefineGradients)},
      {"refine_margin", SettingType::kDouble, "0.0001", "refine: robustness margin", {}},
      {"refine_iterations", SettingType::kInt, "300", "refine: L-BFGS iterations per round", {}},
  };
}

LearningConfig ReadLearningSettings(const runner::Settings& s) {
  LearningConfig config;
  config.hidden = ParseWidths(s, "hidden");
  config.dmp.basis = static_cast<int>(s.GetInt("basis"));
  config.dmp.form = s.GetEnum("dmp_form", kDmpForms);
  learn::train::TrainOptions& train = config.train;
  train.epochs = static_cast<int>(s.GetInt("epochs"));
  train.batch_size = static_cast<int>(s.GetInt("batch_size"));
  train.learning_rate = s.GetDouble("learning_rate");
  train.eta = s.GetDouble("eta");
  train.imitation = s.GetEnum("imitation", kImitationLosses);
  train.ltl.gamma = s.GetDouble("gamma");
  train.ltl.normalization = s.GetEnum("soft", kSoftNormalizations);
  train.ltl.zeta = s.GetDouble("zeta");
  train.ltl.false_loss = s.GetDouble("false_loss");
  train.ltl.semantics = s.GetEnum("semantics", kSemantics);
  train.ltl.margin = s.GetDouble("margin");
  train.ltl.robustness.temperature = s.GetDouble("temperature");
  train.ltl.robustness.agm_scale = s.GetDouble("agm_scale");
  train.ltl.robustness.dgmsr_eps = s.GetDouble("dgmsr_eps");
  train.ltl.robustness.dgmsr_p = static_cast<int>(s.GetInt("dgmsr_p"));
  train.ltl.robustness.dgmsr_weight = s.GetDouble("dgmsr_weight");
  train.epsilon = s.GetDouble("epsilon");
  train.iterations = static_cast<int>(s.GetInt("iterations"));
  train.adversary = s.GetEnum("adversary", kAdversaries);
  train.log_every = static_cast<int>(s.GetInt("log_every"));
  learn::train::RefineOptions& refine = config.refine;
  refine.eta = s.GetDouble("refine_eta");
  refine.gradient = s.GetEnum("refine_gradient", kRefineGradients);
  refine.margin = s.GetDouble("refine_margin");
  refine.max_iterations = static_cast<int>(s.GetInt("refine_iterations"));
  return config;
}

void ValidateLearningSettings(const runner::Settings& s) {
  s.RequireIn("epochs", kEpochs);
  s.RequireIn("batch_size", kBatchSize);
  s.RequireIn("iterations", kIterations);
  s.RequireIn("log_every", kLogEvery);
  s.RequireIn("basis", kBasis);
  s.RequireIn("refine_iterations", kRefineIterations);
  s.RequireIn("learning_rate", kLearningRate);
  s.RequireIn("eta", kWeight);
  s.RequireIn("gamma", kGamma);
  s.RequireIn("zeta", kPositiveWeight);
  s.RequireIn("false_loss", kPositiveWeight);
  s.RequireIn("epsilon", kEpsilon);
  s.RequireIn("refine_eta", kWeight);
  s.RequireIn("refine_margin", kRefineMargin);
  s.RequireIn("margin", kMargin);
  s.RequireIn("temperature", kTemperature);
  s.RequireIn("agm_scale", kAgmScale);
  s.RequireIn("dgmsr_eps", kDgmsrEps);
  s.RequireIn("dgmsr_p", kDgmsrP);
  s.RequireIn("dgmsr_weight", kAgmScale);
  // Every enum setting through its table, so a name the table lacks stops the sweep before
  // any run instead of failing the first run that reads it.
  ReadLearningSettings(s);
}

}  // namespace ltldmp::experiments
