#include "learn/ltl/evaluate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/format_number.h"
#include "base/input_error.h"
#include "learn/ltl/adjoint.h"
#include "learn/ltl/boolean.h"
#include "learn/ltl/forward_impl.h"
#include "learn/ltl/robustness_adjoint.h"

namespace ltldmp::learn::ltl {

void LossOptions::Validate() const {
  auto number = [](double v) { return base::FormatSignificant(v, 6); };
  if (!std::isfinite(gamma) || gamma < 0) {
    throw base::InputError("LossOptions.gamma: expected a finite number >= 0, got " +
                           number(gamma));
  }
  if (!std::isfinite(margin) || margin < 0) {
    throw base::InputError("LossOptions.margin: expected a finite number >= 0, got " +
                           number(margin));
  }
  if (!std::isfinite(zeta) || zeta <= 0) {
    throw base::InputError("LossOptions.zeta: expected a finite number > 0, got " + number(zeta));
  }
  if (!std::isfinite(false_loss) || false_loss <= 0) {
    throw base::InputError("LossOptions.false_loss: expected a finite number > 0, got " +
                           number(false_loss));
  }
  robustness.Validate();
}

void RobustnessParameters::Validate() const {
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0) {
      throw base::InputError(std::string("RobustnessParameters.") + field +
                             ": expected a finite number > 0, got " +
                             base::FormatSignificant(v, 6));
    }
  };
  positive("temperature", temperature);
  positive("agm_scale", agm_scale);
  positive("dgmsr_eps", dgmsr_eps);
  positive("dgmsr_weight", dgmsr_weight);
  if (dgmsr_p < 1 || dgmsr_p > 64) {
    throw base::InputError("RobustnessParameters.dgmsr_p: expected an integer in [1, 64], got " +
                           std::to_string(dgmsr_p));
  }
}

struct Evaluator::Workspace {
  internal::ForwardState<double> forward;
  internal::AdjointState adjoint;
  std::vector<std::vector<int8_t>> memo;
  internal::RobustnessState<double> robustness;
  internal::RobustnessAdjoint robustness_adjoint;
};

Evaluator::Evaluator(std::shared_ptr<const CompiledFormula> formula)
    : formula_(std::move(formula)), workspace_(std::make_unique<Workspace>()) {
  if (!formula_) throw base::InputError("Evaluator: null formula");
}
Evaluator::~Evaluator() = default;
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;

namespace {
void CheckIndex(int at, int length) {
  if (at < 0 || at >= length) {
    throw base::InputError("evaluation index " + std::to_string(at) +
                           " is outside the trace (expected 0 <= index < " +
                           std::to_string(length) + ")");
  }
}
// A term such as sqrt(q) or 1 / q can be undefined for some samples of a finite trace.
void CheckTerms(const internal::Program& program, const std::vector<internal::Values<double>>& terms) {
  for (size_t k = 0; k < terms.size(); ++k) {
    if (terms[k].allFinite()) continue;
    for (Eigen::Index t = 0; t < terms[k].rows(); ++t) {
      for (Eigen::Index c = 0; c < terms[k].cols(); ++c) {
        if (std::isfinite(terms[k](t, c))) continue;
        throw base::InputError(
            "the term '" + internal::TermToString(program, static_cast<int>(k)) + "' is " +
            std::to_string(terms[k](t, c)) + " at sample " + std::to_string(t) +
            (terms[k].cols() > 1 ? " component " + std::to_string(c) : std::string()) +
            " (expected a finite value; check divisions, sqrt and ^ of negative values)");
      }
    }
  }
}
// Zeros `gradient` and shapes it like `trace`.
void ZeroLike(const Trace& trace, Trace* gradient) {
  gradient->signals.resize(trace.signals.size());
  for (size_t k = 0; k < trace.signals.size(); ++k) {
    gradient->signals[k].setZero(trace.signals[k].rows(), trace.signals[k].cols());
  }
  gradient->constants.resize(trace.constants.size());
  for (size_t k = 0; k < trace.constants.size(); ++k) {
    gradient->constants[k].setZero(trace.constants[k].size());
  }
}
}  // namespace

double Evaluator::Robustness(const Trace& trace, const LossOptions& options, int at,
                             Trace* gradient, double* positive, double* negative) {
  options.Validate();
  if (options.semantics == Semantics::kLoss) {
    throw base::InputError(
        "robustness: the semantics 'loss' has no signed robustness (choose classical, lse, agm, "
        "dgmsr or cumulative)");
  }
  formula_->CheckTrace(trace);
  CheckIndex(at, trace.length());
  const internal::Program& program = formula_->program();
  internal::RobustnessState<double>& state = workspace_->robustness;
  double plus = 0, minus = 0;
  const double rho = internal::RobustnessOf(program, trace, options, at, &state, &plus, &minus);
  CheckTerms(program, state.terms);
  internal::Part part = internal::Part::kValue;
  if (options.semantics == Semantics::kCumulative) {
    if (positive != nullptr) *positive = plus;
    if (negative != nullptr) *negative = minus;
    part = plus > 0 ? internal::Part::kPositive : internal::Part::kNegative;
  }
  if (gradient != nullptr) {
    ZeroLike(trace, gradient);
    const internal::SemanticsSpec spec = internal::SpecOf(options, part);
    // The state holds the last part computed (rho-); recompute rho+ when it is the one read.
    if (part == internal::Part::kPositive)
      internal::ForwardRobustness(program, trace, spec, at, &state);
    internal::RobustnessBackward(program, spec, state, at, 1.0, &workspace_->robustness_adjoint,
                                 gradient);
  }
  return rho;
}

double Evaluator::Loss(const Trace& trace, const LossOptions& options, int at) {
  if (options.semantics != Semantics::kLoss) {
    return std::max(0.0, options.margin - Robustness(trace, options, at));
  }
  options.Validate();
  formula_->CheckTrace(trace);
  CheckIndex(at, trace.length());
  const double loss = internal::ForwardLoss(formula_->program(), trace, options, options.gamma,
                                            options.margin, at, &workspace_->forward);
  CheckTerms(formula_->program(), workspace_->forward.terms);
  return loss;
}

double Evaluator::LossAndGradient(const Trace& trace, const LossOptions& options, int at,
                                  Trace* gradient) {
  if (gradient == nullptr) throw base::InputError("LossAndGradient: null gradient");
  if (options.semantics != Semantics::kLoss) {
    // d/d trace of max(0, margin - rho): -d rho where the hinge is active and rho finite.
    const double gap = options.margin - Robustness(trace, options, at, gradient);
    if (gap > 0 && std::isfinite(gap)) {
      for (auto& signal : gradient->signals) signal = -signal;
      for (auto& constant : gradient->constants) constant = -constant;
    } else {
      ZeroLike(trace, gradient);
    }
    return std::max(0.0, gap);
  }
  const double loss = Loss(trace, options, at);
  ZeroLike(trace, gradient);
  internal::Backward(formula_->program(), options, workspace_->forward, at,
                     &workspace_->adjoint, gradient);
  return loss;
}

bool Evaluator::Satisfied(const Trace& trace, int at) {
  formula_->CheckTrace(trace);
  CheckIndex(at, trace.length());
  internal::EvaluateTerms(formula_->program(), trace, trace.length(),
                          &workspace_->forward.terms);
  CheckTerms(formula_->program(), workspace_->forward.terms);
  return internal::Holds(formula_->program(), workspace_->forward.terms, trace.length(), at,
                         &workspace_->memo);
}

Evaluation Evaluator::Evaluate(const Trace& trace, const LossOptions& options, int at) {
  Evaluation result;
  if (options.semantics != Semantics::kLoss) {
    result.robustness = Robustness(trace, options, at, nullptr, &result.robustness_positive,
                                   &result.robustness_negative);
    result.loss = std::max(0.0, options.margin - result.robustness);
  } else {
    result.loss = Loss(trace, options, at);
  }
  result.exact_loss = internal::ForwardLoss(formula_->program(), trace, options, 0.0, 0.0, at,
                                            &workspace_->forward);
  // The forward pass left the term values in the workspace: reuse them for the verdict.
  result.satisfied = internal::Holds(formula_->program(), workspace_->forward.terms,
                                     trace.length(), at, &workspace_->memo);
  return result;
}

std::vector<Evaluation> EvaluateBatch(std::shared_ptr<const CompiledFormula> formula,
                                      const std::vector<Trace>& traces,
                                      const LossOptions& options, int at) {
  Evaluator evaluator(std::move(formula));
  std::vector<Evaluation> results;
  results.reserve(traces.size());
  for (const Trace& trace : traces) results.push_back(evaluator.Evaluate(trace, options, at));
  return results;
}

std::vector<double> LossAndGradientBatch(std::shared_ptr<const CompiledFormula> formula,
                                         const std::vector<Trace>& traces,
                                         const LossOptions& options, int at,
                                         std::vector<Trace>* gradients) {
  if (gradients == nullptr) throw base::InputError("LossAndGradientBatch: null gradients");
  Evaluator evaluator(std::move(formula));
  gradients->resize(traces.size());
  std::vector<double> losses(traces.size());
  for (size_t i = 0; i < traces.size(); ++i) {
    losses[i] = evaluator.LossAndGradient(traces[i], options, at, &(*gradients)[i]);
  }
  return losses;
}

}  // namespace ltldmp::learn::ltl
