#include "learn/train/refine.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "base/input_error.h"
#include "learn/train/motion_loss.h"
#include "learn/train/refine_objective.h"

namespace ltldmp::learn::train {
namespace {

// The same objective with the analytic gradient of MotionLoss.
class AdjointObjective : public ceres::FirstOrderFunction {
 public:
  AdjointObjective(const dmp::Dmp& dmp, const InputLayout& layout,
                   std::shared_ptr<const ltl::CompiledFormula> formula,
                   const Eigen::VectorXd& inputs, const Eigen::MatrixXd& demonstration,
                   const RefineOptions& options, double eta)
      : loss_(dmp, layout, std::move(formula), options.ltl, options.imitation),
        rows_(dmp.basis()), cols_(layout.dims()), inputs_(inputs),
        demonstration_(demonstration), eta_(eta) {}

  int NumParameters() const override { return rows_ * cols_; }

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::MatrixXd weights = Eigen::Map<const Eigen::MatrixXd>(parameters, rows_, cols_);
    *cost = loss_.Evaluate(inputs_, weights, &demonstration_, 1.0, eta_,
                           gradient ? &d_weights_ : nullptr, nullptr).total;
    if (gradient != nullptr) {
      Eigen::Map<Eigen::MatrixXd>(gradient, rows_, cols_) = d_weights_;
    }
    return std::isfinite(*cost);
  }

 private:
  // Evaluation state (the LTL evaluator's buffers); Ceres calls Evaluate from one thread.
  mutable MotionLoss loss_;
  mutable Eigen::MatrixXd d_weights_;
  int rows_, cols_;
  const Eigen::VectorXd& inputs_;
  const Eigen::MatrixXd& demonstration_;
  double eta_;
};

}  // namespace

void RefineOptions::Validate() const {
  auto fail = [](const std::string& field, const std::string& expected) {
    throw base::InputError("RefineOptions." + field + ": expected " + expected);
  };
  if (!std::isfinite(eta) || eta < 0) fail("eta", "a finite number >= 0");
  if (max_iterations < 1) fail("max_iterations", ">= 1");
  if (!std::isfinite(function_tolerance) || function_tolerance <= 0) {
    fail("function_tolerance", "a finite number > 0");
  }
  if (rounds < 1) fail("rounds", ">= 1");
  if (!std::isfinite(eta_growth) || eta_growth < 1) fail("eta_growth", "a finite number >= 1");
  if (!std::isfinite(margin) || margin < 0) fail("margin", "a finite number >= 0");
  if (!std::isfinite(exact_tolerance) || exact_tolerance < 0) {
    fail("exact_tolerance", "a finite number >= 0");
  }
  ltl.Validate();
}

namespace {

void ValidateRefineInputs(const dmp::Dmp& dmp, const InputLayout& layout,
                          const Eigen::VectorXd& inputs, const Eigen::MatrixXd& demonstration,
                          const Eigen::MatrixXd* weights) {
  if (weights == nullptr) throw base::InputError("Refine: null weights");
  if (weights->rows() != dmp.basis() || weights->cols() != layout.dims()) {
    throw base::InputError("Refine: expected weights " + std::to_string(dmp.basis()) + " x " +
                           std::to_string(layout.dims()) + ", got " +
                           std::to_string(weights->rows()) + " x " +
                           std::to_string(weights->cols()));
  }
  if (inputs.size() != layout.size()) {
    throw base::InputError("Refine: expected " + std::to_string(layout.size()) + " inputs, got " +
                           std::to_string(inputs.size()));
  }
  if (demonstration.rows() != dmp.samples() || demonstration.cols() != layout.dims()) {
    throw base::InputError("Refine: expected a demonstration of " + std::to_string(dmp.samples()) +
                           " x " + std::to_string(layout.dims()));
  }
}

// What the report measures of a set of weights: the imitation loss of their rollout and the
// spec's evaluation without the margin (one evaluator and trace buffer for every call).
class RefineMeasure {
 public:
  RefineMeasure(const dmp::Dmp& dmp, const InputLayout& layout,
                std::shared_ptr<const ltl::CompiledFormula> formula, const Eigen::VectorXd& inputs,
                const Eigen::MatrixXd& demonstration, const RefineOptions& options,
                const ltl::LossOptions& report_options)
      : dmp_(dmp),
        layout_(layout),
        inputs_(inputs),
        demonstration_(demonstration),
        options_(options),
        report_options_(report_options),
        evaluator_(std::move(formula)) {}

  void operator()(const Eigen::MatrixXd& w, double* imitation, ltl::Evaluation* evaluation) {
    const Eigen::MatrixXd rollout =
        dmp_.Rollout<double>(inputs_.segment(layout_.start().offset, layout_.dims()),
                             inputs_.segment(layout_.goal().offset, layout_.dims()), w);
    *imitation = Imitation<double>(rollout, demonstration_, options_.imitation);
    layout_.Bind(rollout, inputs_, &trace_);
    *evaluation = evaluator_.Evaluate(trace_, report_options_, 0);
  }

 private:
  const dmp::Dmp& dmp_;
  const InputLayout& layout_;
  const Eigen::VectorXd& inputs_;
  const Eigen::MatrixXd& demonstration_;
  const RefineOptions& options_;
  const ltl::LossOptions& report_options_;
  ltl::Evaluator evaluator_;
  ltl::Trace trace_;
};

// One round of L-BFGS at weight `eta` on the constraint loss, from and into `parameters`.
ceres::GradientProblemSolver::Summary SolveRound(
    const dmp::Dmp& dmp, const InputLayout& layout,
    const std::shared_ptr<const ltl::CompiledFormula>& formula, const Eigen::VectorXd& inputs,
    const Eigen::MatrixXd& demonstration, const RefineOptions& options,
    const RefineOptions& solve_options, double eta, Eigen::VectorXd& parameters) {
  ceres::FirstOrderFunction* objective =
      options.gradient == RefineGradient::kAutodiff
          ? (options.ltl.semantics == ltl::Semantics::kLoss
                 ? static_cast<ceres::FirstOrderFunction*>(new internal::RefineObjective<false>(
                       dmp, layout, *formula, inputs, demonstration, solve_options, eta))
                 : internal::NewSignedRefineObjective(dmp, layout, *formula, inputs, demonstration,
                                                      solve_options, eta))
          : new AdjointObjective(dmp, layout, formula, inputs, demonstration, solve_options, eta);
  ceres::GradientProblem problem(objective);  // takes ownership
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, problem, parameters.data(), &summary);
  return summary;
}

// The better of two rounds: lower exact loss, then lower imitation loss.
bool Better(const ltl::Evaluation& a, double a_imitation, const ltl::Evaluation& b,
            double b_imitation) {
  if (a.exact_loss != b.exact_loss) return a.exact_loss < b.exact_loss;
  return a_imitation < b_imitation;
}

}  // namespace

RefineReport Refine(const dmp::Dmp& dmp, const InputLayout& layout, const std::string& spec,
                    const Eigen::VectorXd& inputs, const Eigen::MatrixXd& demonstration,
                    const RefineOptions& options, Eigen::MatrixXd* weights) {
  options.Validate();
  ValidateRefineInputs(dmp, layout, inputs, demonstration, weights);
  const auto start_time = std::chrono::steady_clock::now();
  RefineOptions solve_options = options;  // what the solver minimises: with the margin
  solve_options.ltl.margin = options.margin;
  ltl::LossOptions report_options = options.ltl;  // what the report measures: without
  report_options.margin = 0;
  auto formula = ltl::CompiledFormula::Compile(spec, layout.MakeSignature());
  RefineMeasure measure(dmp, layout, formula, inputs, demonstration, options, report_options);

  RefineReport report;
  ltl::Evaluation evaluation;
  measure(*weights, &report.imitation_before, &evaluation);
  report.constraint_before = evaluation.loss;
  report.exact_before = evaluation.exact_loss;
  report.satisfied_before = evaluation.satisfied;

  Eigen::VectorXd parameters = Eigen::Map<const Eigen::VectorXd>(weights->data(), weights->size());
  // A later round at a larger eta restarts from the previous round's end and can land on a
  // worse exact loss (L-BFGS on a non-smooth-looking objective); the report and the weights are
  // those of the best round: lowest exact loss, then lowest imitation loss.
  Eigen::VectorXd best_parameters = parameters;
  ltl::Evaluation best_evaluation = evaluation;
  double best_imitation = report.imitation_before;
  bool have_best = false;
  double eta = options.eta;
  for (int round = 0; round < options.rounds; ++round, eta *= options.eta_growth) {
    const ceres::GradientProblemSolver::Summary summary = SolveRound(
        dmp, layout, formula, inputs, demonstration, options, solve_options, eta, parameters);
    report.rounds = round + 1;
    report.eta_used = eta;
    report.iterations += static_cast<int>(summary.iterations.size());
    report.evaluations += summary.num_gradient_evaluations;
    report.termination = summary.message;
    const Eigen::Map<const Eigen::MatrixXd> refined(parameters.data(), weights->rows(), weights->cols());
    double imitation = 0;
    measure(refined, &imitation, &evaluation);
    if (!have_best || Better(evaluation, imitation, best_evaluation, best_imitation)) {
      have_best = true;
      best_parameters = parameters;
      best_evaluation = evaluation;
      best_imitation = imitation;
      report.best_round = round + 1;
    }
    if (evaluation.satisfied || evaluation.exact_loss <= options.exact_tolerance) break;
  }
  *weights = Eigen::Map<const Eigen::MatrixXd>(best_parameters.data(), weights->rows(),
                                              weights->cols());
  report.imitation_after = best_imitation;
  report.constraint_after = best_evaluation.loss;
  report.exact_after = best_evaluation.exact_loss;
  report.satisfied_after = best_evaluation.satisfied;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return report;
}

}  // namespace ltldmp::learn::train
