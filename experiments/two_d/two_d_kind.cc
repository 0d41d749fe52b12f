#include "experiments/two_d/two_d_kind.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "base/atomic_file.h"
#include "experiments/learning_settings.h"
#include "experiments/two_d/two_d_run.h"
#include "learn/ltl/compile.h"

namespace ltldmp::experiments {
namespace {

using runner::IntegerRange;
using runner::SettingType;

// Maxima beyond which a value is a typo: 100 times the committed files' largest (train_count
// 100, test_count 20, save_scenes 1, rounded up); seeds as every kind's.
const IntegerRange kSeed{0, kMaxSeed};
const IntegerRange kTrainCount{1, 10000};
const IntegerRange kTestCount{0, 10000};
const IntegerRange kSaveScenes{0, 1000};

std::string Format(double value) { return FormatMetric(value); }

TwoDConfig ToConfig(const runner::Settings& s) {
  TwoDConfig config;
  config.task = learn::demos::ParseTask(s.GetString("task"));
  config.variant = learn::demos::ParseSpecVariant(s.GetString("spec_variant"));
  config.mode = s.GetEnum("mode", kTwoDModeNames);
  config.train_count = static_cast<int>(s.GetInt("train_count"));
  config.test_count = static_cast<int>(s.GetInt("test_count"));
  config.seed = static_cast<std::uint64_t>(s.GetInt("seed"));
  const LearningConfig learning = ReadLearningSettings(s);
  config.hidden = learning.hidden;
  config.dmp = learning.dmp;
  config.train = learning.train;
  config.refine = learning.refine;
  config.save_scenes = static_cast<int>(s.GetInt("save_scenes"));
  config.spec = s.GetString("spec");
  return config;
}

void Validate(const runner::Settings& s) {
  s.RequireIn("train_count", kTrainCount);
  s.RequireIn("test_count", kTestCount);
  s.RequireIn("seed", kSeed);
  s.RequireIn("save_scenes", kSaveScenes);
  ValidateLearningSettings(s);
  if (!s.GetString("spec").empty()) {
    try {
      learn::ltl::CompiledFormula::Compile(s.GetString("spec"), TwoDLayout().MakeSignature());
    } catch (const std::exception& e) {
      s.Reject("spec", std::string("a formula over p, start, goal, o1, o2, o3 (") + e.what() + ")");
    }
  }
}

void AddMetrics(const char* prefix, const learn::train::SetMetrics& m,
                std::vector<std::pair<std::string, std::string>>* out) {
  const std::string p = prefix;
  out->push_back({p + "_imitation", Format(m.imitation)});
  out->push_back({p + "_constraint_soft", Format(m.constraint_soft)});
  out->push_back({p + "_constraint_exact", Format(m.constraint_exact)});
  out->push_back({p + "_satisfied", Format(m.satisfied)});
}

// scenes.csv: one row per saved scene with its inputs (start, goal, o1, o2, o3 as x/y pairs);
// trajectories.csv: one row per scene and sample with the demonstration and the learned motion.
void WriteSavedScenes(const std::vector<SavedScene>& saved, const std::filesystem::path& dir) {
  std::string scenes = "set,scene";
  for (std::string_view name : learn::demos::kSceneConstantNames) {
    scenes += "," + std::string(name) + "_x," + std::string(name) + "_y";
  }
  scenes += "\n";
  std::string trajectories = "set,scene,sample,demo_x,demo_y,learned_x,learned_y\n";
  for (const SavedScene& scene : saved) {
    const std::string key = scene.set + "," + std::to_string(scene.index);
    scenes += key;
    for (Eigen::Index i = 0; i < scene.inputs.size(); ++i) scenes += "," + Format(scene.inputs(i));
    scenes += "\n";
    for (Eigen::Index t = 0; t < scene.demonstration.rows(); ++t) {
      trajectories += key + "," + std::to_string(t) + "," + Format(scene.demonstration(t, 0)) +
                      "," + Format(scene.demonstration(t, 1)) + "," +
                      Format(scene.learned(t, 0)) + "," + Format(scene.learned(t, 1)) + "\n";
    }
  }
  base::WriteFileAtomically(dir / "scenes.csv", scenes);
  base::WriteFileAtomically(dir / "trajectories.csv", trajectories);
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
  if (!result.saved.empty()) WriteSavedScenes(result.saved, context.output_dir());
  return output;
}

}  // namespace

runner::ExperimentKind TwoDKind() {
  runner::ExperimentKind kind;
  kind.name = "two_d";
  kind.help =
      "The paper's 2-D experiments (section IV-A): generate demonstrations of a task from the "
      "seed, train the network (unconstrained, constrained on the training inputs, "
      "adversarial, or refined = constrained then Ceres refinement of each scene), and report "
      "imitation and constraint losses (soft with the given gamma, exact, share satisfied) on "
      "the training and test scenes.";
  kind.settings = {
      {"task", SettingType::kString, "avoid", "2-D task", {"avoid", "patrol", "steady", "slow"}},
      {"mode", SettingType::kString, "constrained",
       "training mode (train and refine: the old names of constrained and refined, still "
       "accepted)",
       runner::NamesOf(kTwoDModeNames)},
      {"spec_variant",
       SettingType::kString,
       "paper",
       "the paper's formulas or the authors' code's (avoid: distance > 0.1; slow: < 0.01)",
       {"paper", "authors"}},
      {"spec",
       SettingType::kString,
       "",
       "formula over p, start, goal, o1, o2, o3 replacing the task's (empty: the task's)",
       {}},
      {"seed", SettingType::kInt, "0", "seed of the data, the initialisation and training", {}},
      {"train_count", SettingType::kInt, "1", "training demonstrations (1: one-shot)", {}},
      {"test_count", SettingType::kInt, "0", "unseen test scenes", {}},
      {"save_scenes",
       SettingType::kInt,
       "0",
       "write the first this many train and test scenes (inputs, demonstration, learned motion) "
       "to files/<run>/scenes.csv and trajectories.csv, for figures",
       {}},
  };
  const std::vector<runner::SettingSpec> shared = LearningSettings();
  kind.settings.insert(kind.settings.end() - 1, shared.begin(), shared.end());
  kind.metrics = {"train_imitation", "train_constraint_soft", "train_constraint_exact",
                  "train_satisfied", "test_imitation", "test_constraint_soft",
                  "test_constraint_exact", "test_satisfied", "refined_satisfied",
                  "train_seconds", "refine_seconds"};
  kind.run = Run;
  kind.validate = Validate;
  return kind;
}

}  // namespace ltldmp::experiments
