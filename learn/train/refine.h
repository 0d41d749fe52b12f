#pragma once
// Refinement of one scene's DMP weights with Ceres (one-shot elaboration and test-time
// repair): starting from the network's weights, minimise imitation + eta * constraint over
// the weights with ceres::GradientProblemSolver (L-BFGS). Gradients come from Ceres' Jets
// through the templated rollout and the templated temporal-logic loss (forward-mode automatic
// differentiation, in chunks of kRefineJetWidth weights). If the refined motion still
// violates the specification, eta is multiplied by `eta_growth` and the solve repeated, up to
// `rounds` times (a penalty continuation; the report says which eta was needed).

#include <Eigen/Core>
#include <string>

#include "base/input_error.h"
#include "base/name_table.h"
#include "learn/dmp/dmp.h"
#include "learn/ltl/evaluate.h"
#include "learn/train/imitation.h"
#include "learn/train/input_layout.h"

namespace ltldmp::learn::train {

inline constexpr int kRefineJetWidth = 16;

// Where the solver's gradients come from.
enum class RefineGradient {
  kAutodiff,  // ceres::Jet through the templated rollout and loss (the reference)
  kAdjoint,   // the analytic adjoints of the DMP and the LTL loss (same values, faster)
};

/// Their names in files and on the command line.
inline constexpr base::Named<RefineGradient> kRefineGradientNames[] = {
    {"autodiff", RefineGradient::kAutodiff}, {"adjoint", RefineGradient::kAdjoint}};

struct RefineOptions {
  double eta = 1.0;
  ImitationLoss imitation = ImitationLoss::kSquared;
  ltl::LossOptions ltl;
  RefineGradient gradient = RefineGradient::kAutodiff;
  int max_iterations = 300;  // L-BFGS iterations per round
  double function_tolerance = 1e-10;  // Ceres' relative decrease test
  int rounds = 4;            // solves at eta, eta * growth, ... until satisfied
  double eta_growth = 10.0;
  // Robustness margin of the minimised loss (ltl::LossOptions::margin): the soft orders must
  // hold by this much, so that the refined motion satisfies the formula itself, not only to
  // the solver's tolerance. Reports use margin 0.
  double margin = 1e-4;
  // Rounds stop once the exact loss is at most this (e.g. for `p == o`, which a sampled
  // motion meets only approximately) or the motion satisfies the formula.
  double exact_tolerance = 1e-7;
  // Throws base::InputError naming the bad field.
  void Validate() const;
};

struct RefineReport {
  double imitation_before = 0, constraint_before = 0, exact_before = 0;
  bool satisfied_before = false;
  double imitation_after = 0, constraint_after = 0, exact_after = 0;
  bool satisfied_after = false;
  double eta_used = 0;  // eta of the last round
  int rounds = 0;       // rounds run
  int best_round = 0;   // the round whose weights are returned (lowest exact, then imitation)
  int iterations = 0;   // L-BFGS iterations over all rounds
  int evaluations = 0;  // gradient evaluations over all rounds
  std::string termination;  // Ceres' message for the last round
  double seconds = 0;
};

// Refines `weights` (N x D, in: the start, out: the refined weights) for the scene `inputs`
// and its `demonstration` (T x D). `spec` is compiled against layout.MakeSignature().
RefineReport Refine(const dmp::Dmp& dmp, const InputLayout& layout, const std::string& spec,
                    const Eigen::VectorXd& inputs, const Eigen::MatrixXd& demonstration,
                    const RefineOptions& options, Eigen::MatrixXd* weights);

}  // namespace ltldmp::learn::train
