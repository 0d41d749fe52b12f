#include "learn/ltl/evaluate.h"

#include <cmath>
#include <string>

#include "base/format_number.h"
#include "base/input_error.h"
#include "learn/ltl/adjoint.h"
#include "learn/ltl/boolean.h"
#include "learn/ltl/forward_impl.h"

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
}

struct Evaluator::Workspace {
  internal::ForwardState<double> forward;
  internal::AdjointState adjoint;
  std::vector<std::vector<int8_t>> memo;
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
}  // namespace

double Evaluator::Loss(const Trace& trace, const LossOptions& options, int at) {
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
  const double loss = Loss(trace, options, at);
  gradient->signals.resize(trace.signals.size());
  for (size_t k = 0; k < trace.signals.size(); ++k) {
    gradient->signals[k].setZero(trace.signals[k].rows(), trace.signals[k].cols());
  }
  gradient->constants.resize(trace.constants.size());
  for (size_t k = 0; k < trace.constants.size(); ++k) {
    gradient->constants[k].setZero(trace.constants[k].size());
  }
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
  result.loss = Loss(trace, options, at);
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
