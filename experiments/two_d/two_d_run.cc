#include "experiments/two_d/two_d_run.h"

#include <algorithm>
#include <chrono>
#include <random>
#include <stdexcept>

#include "base/input_error.h"
#include "experiments/learning_wiring.h"

namespace ltldmp::experiments {

namespace demos = learn::demos;
namespace train = learn::train;

std::string_view TwoDModeName(TwoDMode mode) { return base::NameOf(kTwoDModeNames, mode); }

train::InputLayout TwoDLayout() {
  std::vector<train::InputSlice> slices;
  for (size_t i = 0; i < demos::kSceneConstantNames.size(); ++i) {
    slices.push_back({std::string(demos::kSceneConstantNames[i]), static_cast<int>(2 * i), 2});
  }
  return train::InputLayout(std::move(slices), "start", "goal");
}

namespace {
std::vector<train::Example> ToExamples(const std::vector<demos::Demonstration>& demonstrations) {
  std::vector<train::Example> examples;
  for (const demos::Demonstration& demonstration : demonstrations) {
    examples.push_back({demonstration.scene.Inputs(), demonstration.trajectory});
  }
  return examples;
}

// Replaces each scene's rollout by its Ceres refinement and re-measures the set.
train::SetMetrics RefineSet(const train::Model& model, const std::string& spec,
                            const std::vector<train::Example>& examples,
                            const train::TrainOptions& options, train::RefineOptions refine,
                            int* satisfied, std::vector<Eigen::MatrixXd>* refined_weights) {
  train::SetMetrics metrics;
  metrics.count = static_cast<int>(examples.size());
  if (examples.empty()) return metrics;
  refine = RefineOptionsFor(refine, options);
  for (const train::Example& example : examples) {
    Eigen::MatrixXd weights = model.Weights(example.inputs);
    const train::RefineReport report = train::Refine(model.dmp(), model.layout(), spec,
                                                     example.inputs, example.demonstration,
                                                     refine, &weights);
    metrics.Add(report.imitation_after, report.constraint_after, report.exact_after,
                report.satisfied_after);
    refined_weights->push_back(std::move(weights));
    *satisfied += report.satisfied_after ? 1 : 0;
  }
  metrics.Average();
  return metrics;
}
}  // namespace

TwoDResult RunTwoD(const TwoDConfig& config, const TwoDProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (config.train_count < 1) throw base::InputError("train_count: expected >= 1");
  if (config.test_count < 0) throw base::InputError("test_count: expected >= 0");
  TwoDResult result;
  result.spec = config.spec.empty() ? std::string(demos::SpecText(config.task, config.variant))
                                    : config.spec;

  // Independent streams for the data, the initialisation and the training, all from the seed.
  std::mt19937_64 data_rng(config.seed);
  const std::vector<train::Example> train_set = ToExamples(
      demos::GenerateDemonstrations(config.task, config.train_count, config.dmp.samples, data_rng));
  const std::vector<train::Example> test_set = ToExamples(
      demos::GenerateDemonstrations(config.task, config.test_count, config.dmp.samples, data_rng));
  std::mt19937_64 init_rng = InitialisationRng(config.seed);
  train::Model model(TwoDLayout(), config.dmp, config.hidden, init_rng);

  const Learning learning = config.mode == TwoDMode::kUnconstrained ? Learning::kImitationOnly
                            : config.mode == TwoDMode::kAdversarial ? Learning::kAdversarial
                                                                    : Learning::kWithSpec;
  const train::TrainOptions options = TrainingOptions(config.train, learning, config.seed);
  const double refine_share = config.mode == TwoDMode::kRefined ? 0.2 : 0.0;
  std::vector<Eigen::MatrixXd> train_weights, test_weights;  // refined, in the refine mode
  result.training = train::Train(&model, result.spec, train_set, test_set, options,
                                 [&](int epoch, int epochs) {
                                   if (progress) {
                                     progress((1 - refine_share) * epoch / epochs,
                                              "epoch " + std::to_string(epoch) + "/" +
                                                  std::to_string(epochs));
                                   }
                                 });
  result.train = result.training.train;
  result.test = result.training.test;
  if (config.mode == TwoDMode::kRefined && result.training.failure.empty()) {
    if (progress) progress(1 - refine_share, "refining");
    const auto refine_start = std::chrono::steady_clock::now();
    result.train = RefineSet(model, result.spec, train_set, options, config.refine,
                             &result.refined_satisfied, &train_weights);
    result.test = RefineSet(model, result.spec, test_set, options, config.refine,
                            &result.refined_satisfied, &test_weights);
    result.refine_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - refine_start).count();
  }
  if (result.training.failure.empty()) {
    auto save = [&](const char* set, const std::vector<train::Example>& examples,
                    const std::vector<Eigen::MatrixXd>& refined) {
      const int count = std::min<int>(config.save_scenes, static_cast<int>(examples.size()));
      for (int i = 0; i < count; ++i) {
        const Eigen::VectorXd& inputs = examples[i].inputs;
        const Eigen::MatrixXd weights = refined.empty() ? model.Weights(inputs) : refined[i];
        result.saved.push_back(
            {set, i, inputs, examples[i].demonstration, model.Rollout(inputs, weights)});
      }
    };
    save("train", train_set, train_weights);
    save("test", test_set, test_weights);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ltldmp::experiments
