#include "learn/train/trainer.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "base/format_number.h"
#include "base/input_error.h"
#include "base/uniform.h"
#include "learn/ltl/ast.h"
#include "learn/nn/adam.h"
#include "learn/train/motion_loss.h"

namespace ltldmp::learn::train {
namespace {

std::string Number(double value) { return base::FormatSignificant(value, 6); }

// Uniform integer in [0, n) straight from the generator's bits, so that a seed gives the same
// run on every standard library (the std distributions are implementation-defined); uniform
// doubles come from base::UniformUnit for the same reason.
// (The modulo's bias, n / 2^64, is far below anything a run can show.)
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n) { return rng() % n; }

void CheckExamples(const Model& model, const std::vector<Example>& examples, const char* which) {
  const int inputs = model.layout().size();
  for (size_t i = 0; i < examples.size(); ++i) {
    const Example& example = examples[i];
    const std::string where = std::string(which) + " example " + std::to_string(i);
    if (example.inputs.size() != inputs) {
      throw base::InputError(where + ": expected " + std::to_string(inputs) + " inputs, got " +
                             std::to_string(example.inputs.size()));
    }
    if (example.demonstration.rows() != model.dmp().samples() ||
        example.demonstration.cols() != model.layout().dims()) {
      throw base::InputError(where + ": expected a demonstration of " +
                             std::to_string(model.dmp().samples()) + " x " +
                             std::to_string(model.layout().dims()) + ", got " +
                             std::to_string(example.demonstration.rows()) + " x " +
                             std::to_string(example.demonstration.cols()));
    }
    if (!example.inputs.allFinite() || !example.demonstration.allFinite()) {
      throw base::InputError(where + ": holds a non-finite value");
    }
  }
}

Eigen::MatrixXd InputMatrix(const std::vector<Example>& examples, const std::vector<int>& order,
                            size_t begin, size_t end) {
  Eigen::MatrixXd inputs(examples[order[begin]].inputs.size(), end - begin);
  for (size_t b = begin; b < end; ++b) inputs.col(b - begin) = examples[order[b]].inputs;
  return inputs;
}

// Raised inside a training step when the numbers stop being finite; Train turns it into
// TrainResult::failure.
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void RequireFinite(const Eigen::MatrixXd& outputs, const char* where) {
  if (!outputs.allFinite()) throw NumericalFailure(std::string("non-finite network output ") + where);
}

SetMetrics EvaluateWith(const Model& model, MotionLoss* loss, const std::vector<Example>& examples) {
  SetMetrics metrics;
  metrics.count = static_cast<int>(examples.size());
  if (examples.empty()) return metrics;
  Eigen::MatrixXd inputs(model.layout().size(), examples.size());
  for (size_t i = 0; i < examples.size(); ++i) inputs.col(i) = examples[i].inputs;
  const Eigen::MatrixXd outputs = model.network().Forward(inputs);
  RequireFinite(outputs, "in evaluation");
  for (size_t i = 0; i < examples.size(); ++i) {
    const Eigen::MatrixXd rollout =
        loss->Rollout(examples[i].inputs, model.WeightsFromOutput(outputs.col(i)));
    Eigen::MatrixXd unused;
    const double imitation =
        ImitationWithGradient(rollout, examples[i].demonstration, loss->imitation(), &unused);
    if (loss->has_spec()) {
      const ltl::Evaluation evaluation = loss->Check(examples[i].inputs, rollout);
      metrics.Add(imitation, evaluation.loss, evaluation.exact_loss, evaluation.satisfied);
    } else {
      metrics.Add(imitation, 0, 0, false);
    }
  }
  metrics.Average();
  return metrics;
}

// The adversary of Algorithm 1 for one minibatch: inputs z within epsilon of `inputs`
// (L-infinity) that lower the loss of the negated specification.
class AdversarySearch {
 public:
  // Descends `target`'s loss (direction -1: the negated spec) or ascends it (+1: the spec).
  AdversarySearch(const Model& model, MotionLoss* target, double direction,
                  const TrainOptions& options)
      : model_(model), target_(target), direction_(direction), options_(options) {}

  Eigen::MatrixXd Find(const Eigen::MatrixXd& inputs, std::mt19937_64& rng) {
    const double epsilon = options_.epsilon;
    Eigen::MatrixXd z = inputs;
    for (Eigen::Index i = 0; i < z.size(); ++i)
      z.data()[i] += epsilon * (2 * base::UniformUnit(rng) - 1);
    if (options_.adversary == Adversary::kRandomSample) return z;
    const double step = 2.5 * epsilon / options_.iterations;
    const nn::Mlp& network = model_.network();
    Eigen::MatrixXd d_outputs(network.outputs(), z.cols());
    Eigen::MatrixXd d_direct(z.rows(), z.cols());
    Eigen::MatrixXd d_weights;
    Eigen::VectorXd d_z;
    for (int iteration = 0; iteration < options_.iterations; ++iteration) {
      const Eigen::MatrixXd& outputs = network.Forward(z, &workspace_);
      RequireFinite(outputs, "at adversarial inputs");
      for (Eigen::Index b = 0; b < z.cols(); ++b) {
        target_->Evaluate(z.col(b), model_.WeightsFromOutput(outputs.col(b)), nullptr, 0.0,
                          1.0, &d_weights, &d_z);
        d_outputs.col(b) = Eigen::Map<const Eigen::VectorXd>(d_weights.data(), d_weights.size());
        d_direct.col(b) = d_z;
      }
      network.Backward(&workspace_, d_outputs, nullptr, &d_network_);
      const Eigen::MatrixXd gradient = d_direct + d_network_;
      z += direction_ * step * gradient.array().sign().matrix();
      z = z.array().max(inputs.array() - epsilon).min(inputs.array() + epsilon).matrix();
    }
    return z;
  }

 private:
  const Model& model_;
  MotionLoss* target_;
  double direction_;
  const TrainOptions& options_;
  nn::Workspace workspace_;
  Eigen::MatrixXd d_network_;
};

}  // namespace

void TrainOptions::Validate() const {
  auto fail = [](const std::string& field, const std::string& expected, const std::string& got) {
    throw base::InputError("TrainOptions." + field + ": expected " + expected + ", got " + got);
  };
  if (epochs < 1) fail("epochs", ">= 1", std::to_string(epochs));
  if (batch_size < 1) fail("batch_size", ">= 1", std::to_string(batch_size));
  if (!std::isfinite(learning_rate) || learning_rate <= 0) {
    fail("learning_rate", "a finite number > 0", Number(learning_rate));
  }
  if (!std::isfinite(eta) || eta < 0) fail("eta", "a finite number >= 0", Number(eta));
  if (!std::isfinite(epsilon) || epsilon < 0) fail("epsilon", "a finite number >= 0", Number(epsilon));
  if (iterations < 1) fail("iterations", ">= 1", std::to_string(iterations));
  if (log_every < 1) fail("log_every", ">= 1", std::to_string(log_every));
  ltl.Validate();
}

SetMetrics Evaluate(const Model& model, const std::string& spec,
                    const std::vector<Example>& examples, const TrainOptions& options) {
  CheckExamples(model, examples, "evaluation");
  auto formula = ltl::CompiledFormula::Compile(spec, model.layout().MakeSignature());
  MotionLoss loss(model.dmp(), model.layout(), formula, options.ltl, options.imitation);
  return EvaluateWith(model, &loss, examples);
}

TrainResult Train(Model* model, const std::string& spec, const std::vector<Example>& train,
                  const std::vector<Example>& test, const TrainOptions& options,
                  const TrainProgress& progress) {
  if (model == nullptr) throw base::InputError("Train: null model");
  options.Validate();
  if (train.empty()) throw base::InputError("Train: no training examples");
  CheckExamples(*model, train, "training");
  CheckExamples(*model, test, "test");

  const auto start_time = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  };
  const ltl::Signature signature = model->layout().MakeSignature();
  auto formula = ltl::CompiledFormula::Compile(spec, signature);
  auto negated = ltl::CompiledFormula::Compile(
      ltl::MakeFormula(ltl::FormulaKind::kNot, {formula->formula_ptr()}), signature);
  MotionLoss loss(model->dmp(), model->layout(), formula, options.ltl, options.imitation);
  MotionLoss negated_loss(model->dmp(), model->layout(), negated, options.ltl, options.imitation);
  AdversarySearch adversary = options.adversary == Adversary::kConstraintAscent
                                  ? AdversarySearch(*model, &loss, +1.0, options)
                                  : AdversarySearch(*model, &negated_loss, -1.0, options);

  nn::Mlp& network = model->mutable_network();
  nn::AdamOptions adam_options;
  adam_options.learning_rate = options.learning_rate;
  nn::Adam adam(adam_options);
  nn::Workspace workspace;
  nn::Gradients gradients;
  std::mt19937_64 rng(options.seed);

  const double constraint_weight = options.mode == TrainMode::kTrain ? options.eta : 0.0;
  std::vector<int> order(train.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  Eigen::MatrixXd d_outputs, d_weights;

  TrainResult result;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[UniformIndex(rng, i)]);
    try {
    for (size_t begin = 0; begin < order.size(); begin += options.batch_size) {
      const size_t end = std::min(order.size(), begin + options.batch_size);
      const double scale = 1.0 / static_cast<double>(end - begin);
      const Eigen::MatrixXd inputs = InputMatrix(train, order, begin, end);
      d_outputs.resize(network.outputs(), inputs.cols());
      // Imitation (and, in the train mode, the constraint) at the true inputs.
      const Eigen::MatrixXd& outputs = network.Forward(inputs, &workspace);
      RequireFinite(outputs, "at the training inputs");
      double batch_loss = 0;
      for (Eigen::Index b = 0; b < inputs.cols(); ++b) {
        const Example& example = train[order[begin + b]];
        batch_loss += loss.Evaluate(example.inputs, model->WeightsFromOutput(outputs.col(b)),
                                    &example.demonstration, 1.0, constraint_weight,
                                    &d_weights, nullptr).total;
        d_outputs.col(b) = scale * Eigen::Map<const Eigen::VectorXd>(d_weights.data(), d_weights.size());
      }
      network.Backward(&workspace, d_outputs, &gradients, nullptr, nn::GradientMode::kOverwrite);
      if (options.mode == TrainMode::kAdversarial) {
        // The constraint at the adversarial inputs.
        const Eigen::MatrixXd z = adversary.Find(inputs, rng);
        const Eigen::MatrixXd& z_outputs = network.Forward(z, &workspace);
        RequireFinite(z_outputs, "at adversarial inputs");
        for (Eigen::Index b = 0; b < z.cols(); ++b) {
          batch_loss += loss.Evaluate(z.col(b), model->WeightsFromOutput(z_outputs.col(b)),
                                      nullptr, 0.0, options.eta, &d_weights, nullptr).total;
          d_outputs.col(b) = scale * Eigen::Map<const Eigen::VectorXd>(d_weights.data(), d_weights.size());
        }
        network.Backward(&workspace, d_outputs, &gradients, nullptr, nn::GradientMode::kAccumulate);
      }
      if (!std::isfinite(batch_loss) || !gradients.flat().allFinite()) {
        result.failure = "non-finite loss or gradient in epoch " + std::to_string(epoch);
        break;
      }
      adam.Step(gradients, &network);
    }
    if (result.failure.empty() && (epoch % options.log_every == 0 || epoch == options.epochs)) {
      EpochLog entry;
      entry.epoch = epoch;
      entry.train = EvaluateWith(*model, &loss, train);
      entry.test = EvaluateWith(*model, &loss, test);
      entry.seconds = elapsed();
      result.log.push_back(entry);
    }
    } catch (const NumericalFailure& failure) {
      result.failure = std::string(failure.what()) + " in epoch " + std::to_string(epoch);
    }
    if (!result.failure.empty()) break;
    if (progress) progress(epoch, options.epochs);
  }
  if (result.failure.empty()) {
    result.train = EvaluateWith(*model, &loss, train);
    result.test = EvaluateWith(*model, &loss, test);
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace ltldmp::learn::train
