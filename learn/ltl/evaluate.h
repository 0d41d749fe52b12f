#pragma once
// Evaluating a compiled formula on a trace: the Boolean verdict (LTL on finite traces), the
// exact loss (max/min, zero exactly when the verdict is "satisfied") and the soft loss
// (soft max/min with temperature gamma) that training minimises, with its gradient with
// respect to every sample of every signal and every constant (an adjoint pass).
// The soft loss is also available templated on the scalar (forward.h) for ceres::Jet.

#include <limits>
#include <memory>
#include <vector>

#include "base/input_error.h"
#include "base/name_table.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/semantics.h"

namespace ltldmp::learn::ltl {

// How a soft max over n values is normalised.
enum class SoftNormalization {
  kSum,   // gamma * ln(sum_i exp(x_i / gamma)): the paper's eq. 11-12
  kMean,  // gamma * ln(mean_i exp(x_i / gamma)): the authors' code; soft max of zeros is 0
};
// The names of SoftNormalization in files, on the command line and in Python.
inline constexpr base::Named<SoftNormalization> kSoftNormalizationNames[] = {
    {"mean", SoftNormalization::kMean}, {"sum", SoftNormalization::kSum}};

struct LossOptions {
  double gamma = 0.005;  // temperature; 0 gives the exact max/min
  SoftNormalization normalization = SoftNormalization::kMean;
  double zeta = 1.0;        // loss of a violated `!=` and of equality in `<` / `>`
  double false_loss = 1.0;  // loss of `false` and of a minimum over an empty set
  // Robustness margin for the soft loss (the one training and refinement minimise): the
  // orders `<=`, `<`, `>=`, `>` count as violated until they hold by `margin`, e.g.
  // max(a - b + margin, 0) for a <= b, so minimising pushes motions strictly inside the
  // constraint. 0 is docs/ltl.md's loss. The exact loss and the verdict never use it.
  double margin = 0.0;
  // kLoss is the paper's loss above. A signed semantics makes the soft loss the hinge
  // max(0, margin - rho) of its robustness rho (so `margin` is in the robustness' units and
  // gamma, zeta and false_loss are not used); the exact loss and the verdict stay as they are.
  Semantics semantics = Semantics::kLoss;
  RobustnessParameters robustness;
  // Throws base::InputError naming the field: gamma and margin must be finite and >= 0,
  // zeta and false_loss finite and > 0 (a zero would make violated formulas look satisfied).
  void Validate() const;
};

struct Evaluation {
  double loss = 0;        // soft loss with the options' gamma
  double exact_loss = 0;  // the same with gamma = 0 (and margin 0)
  bool satisfied = false; // Boolean semantics
  // Signed semantics only (NaN under kLoss): the robustness rho, and for cumulative robustness
  // its parts rho+ >= 0 >= rho- (NaN for the others).
  double robustness = std::numeric_limits<double>::quiet_NaN();
  double robustness_positive = std::numeric_limits<double>::quiet_NaN();
  double robustness_negative = std::numeric_limits<double>::quiet_NaN();
};

// Reusable evaluation state for one compiled formula (like mjData for an mjModel): buffers
// are kept between calls, so repeated evaluation does not allocate. Not thread-safe: use one
// Evaluator per thread. `at` is the sample index the formula is evaluated at (0 <= at < T).
// All methods check the trace (CompiledFormula::CheckTrace), the options and `at`, and throw
// base::InputError on bad input.
class Evaluator {
 public:
  explicit Evaluator(std::shared_ptr<const CompiledFormula> formula);
  ~Evaluator();
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;

  const CompiledFormula& formula() const { return *formula_; }

  // Soft loss (exact when options.gamma == 0).
  double Loss(const Trace& trace, const LossOptions& options, int at = 0);
  // Soft loss and its gradient; `gradient` is reshaped like `trace` and overwritten.
  double LossAndGradient(const Trace& trace, const LossOptions& options, int at,
                         Trace* gradient);
  bool Satisfied(const Trace& trace, int at = 0);
  // Signed robustness under options.semantics (not kLoss: InputError) and, when `gradient` is
  // not null, its gradient (reshaped like `trace`). For cumulative robustness `positive` and
  // `negative`, when not null, receive rho+ and rho- (and the result is rho+ if > 0, else rho-).
  double Robustness(const Trace& trace, const LossOptions& options, int at = 0,
                    Trace* gradient = nullptr, double* positive = nullptr,
                    double* negative = nullptr);
  Evaluation Evaluate(const Trace& trace, const LossOptions& options, int at = 0);

 private:
  struct Workspace;
  std::shared_ptr<const CompiledFormula> formula_;
  std::unique_ptr<Workspace> workspace_;
};

// One formula over many traces (e.g. a batch of rollouts), reusing one Evaluator.
std::vector<Evaluation> EvaluateBatch(std::shared_ptr<const CompiledFormula> formula,
                                      const std::vector<Trace>& traces,
                                      const LossOptions& options, int at = 0);
// Soft losses and gradients of a batch; `gradients` is resized to the batch.
std::vector<double> LossAndGradientBatch(std::shared_ptr<const CompiledFormula> formula,
                                         const std::vector<Trace>& traces,
                                         const LossOptions& options, int at,
                                         std::vector<Trace>* gradients);

}  // namespace ltldmp::learn::ltl
