#pragma once
// Training the model on demonstrations with a temporal-logic specification (paper
// Algorithm 1). Modes:
// - unconstrained: imitation only (paper eq. 4);
// - train: imitation + eta * constraint on the training inputs (eq. 10);
// - adversarial: for each example, find an input z in the L-infinity ball of radius epsilon
//   around its input that violates the specification (projected signed-gradient steps that
//   lower the loss of the NEGATED formula, from a uniform random start), then update on
//   imitation at the true input plus eta * constraint at z. The authors' final code drew z
//   uniformly and took no gradient step: Adversary::kRandomSample keeps that variant.
// Deterministic for a seed: initialisation, shuffling and the adversary's draws all come
// from one generator seeded with TrainOptions::seed.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "base/name_table.h"
#include "learn/ltl/evaluate.h"
#include "learn/train/imitation.h"
#include "learn/train/model.h"

namespace ltldmp::learn::train {

enum class TrainMode { kUnconstrained, kTrain, kAdversarial };
enum class Adversary {
  kProjectedGradient,  // Algorithm 1: projected sign-gradient descent on the negated spec's loss
  kRandomSample,       // the authors' code: one uniform draw in the epsilon box, no steps
  // Projected sign-gradient ascent on the spec's own loss. The negation of an equality atom
  // (`p == o` becomes `p != o`) has zero gradient almost everywhere, so for patrol the
  // negated-loss search never moves; ascending the positive loss does.
  kConstraintAscent,
};

/// Their names in files and on the command line.
inline constexpr base::Named<Adversary> kAdversaryNames[] = {
    {"pgd", Adversary::kProjectedGradient},
    {"ascent", Adversary::kConstraintAscent},
    {"random", Adversary::kRandomSample}};

struct TrainOptions {
  TrainMode mode = TrainMode::kTrain;
  int epochs = 200;
  int batch_size = 32;
  double learning_rate = 1e-3;  // Adam
  double eta = 1.0;             // weight of the constraint loss (paper eq. 10)
  ImitationLoss imitation = ImitationLoss::kSquared;
  ltl::LossOptions ltl;         // gamma, soft max normalisation, zeta, false_loss
  double epsilon = 0.01;        // adversary: L-infinity radius around each input
  int iterations = 10;          // adversary: projected gradient steps (step 2.5 eps / iterations)
  Adversary adversary = Adversary::kProjectedGradient;
  std::uint64_t seed = 0;
  // Epochs between evaluations of the train and test sets for the log (the last epoch is
  // always evaluated).
  int log_every = 1;
  // Throws base::InputError naming the bad field.
  void Validate() const;
};

struct Example {
  Eigen::VectorXd inputs;         // the scene (layout().size())
  Eigen::MatrixXd demonstration;  // T x D
};

// Means over a set of examples of the model's rollouts.
struct SetMetrics {
  double imitation = 0;         // imitation loss (the TrainOptions' kind)
  double constraint_soft = 0;   // soft constraint loss (TrainOptions::ltl)
  double constraint_exact = 0;  // exact constraint loss (gamma = 0)
  double satisfied = 0;         // share of rollouts that satisfy the specification
  int count = 0;

  // Accumulates one rollout's numbers (Add) and turns the sums into means over `count`
  // (Average), so every place that measures a set averages the same way.
  void Add(double rollout_imitation, double soft, double exact, bool rollout_satisfied) {
    imitation += rollout_imitation;
    constraint_soft += soft;
    constraint_exact += exact;
    satisfied += rollout_satisfied ? 1 : 0;
  }
  void Average() {
    if (count == 0) return;
    const double n = static_cast<double>(count);
    imitation /= n;
    constraint_soft /= n;
    constraint_exact /= n;
    satisfied /= n;
  }
};

struct EpochLog {
  int epoch = 0;  // 1-based
  SetMetrics train, test;
  double seconds = 0;  // since the start of training
};

struct TrainResult {
  std::vector<EpochLog> log;
  SetMetrics train, test;  // after the last epoch
  std::string failure;     // non-empty when training stopped early (e.g. non-finite loss)
  double seconds = 0;
};

// Progress: (epochs done, epochs in total).
using TrainProgress = std::function<void(int, int)>;

// Trains `model` in place. `spec` is compiled against model->layout().MakeSignature() (the
// negation for the adversary is derived from it); it is also used for the metrics in the
// unconstrained mode. `test` may be empty. Throws base::InputError on bad options or
// examples; numerical trouble ends training with TrainResult::failure set.
TrainResult Train(Model* model, const std::string& spec, const std::vector<Example>& train,
                  const std::vector<Example>& test, const TrainOptions& options,
                  const TrainProgress& progress = {});

// Metrics of the model's rollouts on a set.
SetMetrics Evaluate(const Model& model, const std::string& spec,
                    const std::vector<Example>& examples, const TrainOptions& options);

}  // namespace ltldmp::learn::train
