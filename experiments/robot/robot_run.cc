#include "experiments/robot/robot_run.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

#include "base/input_error.h"
#include "experiments/learning_wiring.h"
#include "experiments/robot/camera_inputs.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "learn/train/imitation.h"
#include "learn/train/model.h"
#include "render/episode_video.h"

namespace ltldmp::experiments::robot {
namespace {

namespace train = learn::train;

RobotTask ToRobotTask(sim::Task task) {
  return task == sim::Task::kPour ? RobotTask::kPour : RobotTask::kReach;
}

// Layout seeds: scene i of a run's training set and its unseen test scenes, far apart so that
// runs with neighbouring seeds do not share scenes.
std::uint64_t TrainLayoutSeed(std::uint64_t seed, int i) { return seed * 100003ULL + i; }
std::uint64_t TestLayoutSeed(std::uint64_t seed, int i) {
  return seed * 100003ULL + 50000ULL + i;
}

struct SceneData {
  std::uint64_t layout_seed = 0;
  sim::SceneLayout layout;
  sim::PoseTrajectory demonstration;
  train::Example example;  // learned space
  double perception_error_m = 0;
};

// The scene of `layout_seed` with its scripted demonstration, or with `given` instead.
SceneData MakeScene(const RobotConfig& config, std::uint64_t layout_seed,
                    const sim::PoseTrajectory* given = nullptr) {
  SceneData data;
  data.layout_seed = layout_seed;
  data.layout = sim::SampleLayout(config.scene, layout_seed);
  data.demonstration =
      given != nullptr
          ? *given
          : sim::ScriptedDemonstration(config.scene, data.layout, layout_seed, config.demonstrator);
  const RobotTask task = ToRobotTask(config.scene.task);
  data.example.demonstration = ToLearned(data.demonstration.poses);
  std::vector<std::pair<std::string, Eigen::Vector3d>> objects = SceneObjects(task, data.layout);
  if (config.camera_inputs) {
    const sim::Scene physics(config.scene, data.layout, config.carrier);
    const CameraInputs seen = EstimateSceneObjects(physics);
    objects = RequireAllFound(seen);
    data.perception_error_m = seen.max_error_m;
  }
  data.example.inputs = RobotInputs(task, data.example.demonstration, objects);
  return data;
}

std::vector<SceneData> MakeScenes(const RobotConfig& config, int count,
                                  std::uint64_t (*layout_seed)(std::uint64_t, int)) {
  std::vector<SceneData> scenes;
  for (int i = 0; i < count; ++i) scenes.push_back(MakeScene(config, layout_seed(config.seed, i)));
  return scenes;
}

std::vector<SceneData> GivenScenes(const RobotConfig& config) {
  std::vector<SceneData> scenes;
  for (int i = 0; i < config.train_scenes; ++i) {
    const DatasetDemonstration& given = config.demonstrations[static_cast<size_t>(i)];
    scenes.push_back(MakeScene(config, given.layout_seed, &given.trajectory));
  }
  return scenes;
}

void ValidateRobotConfig(const RobotConfig& config) {
  config.scene.Validate();
  if (config.train_scenes < 1) throw base::InputError("train_scenes: expected >= 1");
  if (config.test_scenes < 0) throw base::InputError("test_scenes: expected >= 0");
  if (!config.demonstrations.empty() &&
      static_cast<size_t>(config.train_scenes) > config.demonstrations.size()) {
    throw base::InputError("train_scenes: " + std::to_string(config.train_scenes) +
                           " scenes, but the demonstrations file has " +
                           std::to_string(config.demonstrations.size()) + " to train on");
  }
  for (const DatasetDemonstration& given : config.demonstrations) {
    if (given.trajectory.poses.rows() != config.scene.episode_samples) {
      throw base::InputError("demonstrations: " + given.name + " has " +
                             std::to_string(given.trajectory.poses.rows()) +
                             " samples, the scene's episode_samples is " +
                             std::to_string(config.scene.episode_samples));
    }
  }
  if (config.dmp.samples != config.scene.episode_samples) {
    throw base::InputError("dmp samples (" + std::to_string(config.dmp.samples) +
                           ") must equal the scene's episode_samples (" +
                           std::to_string(config.scene.episode_samples) + ")");
  }
}

// The spec compiled for the task's signals, and its evaluation on learned-space paths (one
// trace buffer reused by every call).
class SpecEvaluator {
 public:
  SpecEvaluator(const std::string& spec, const train::InputLayout& layout)
      : layout_(layout),
        evaluator_(learn::ltl::CompiledFormula::Compile(spec, layout.MakeSignature())) {}

  learn::ltl::Evaluation operator()(const Eigen::MatrixXd& learned, const Eigen::VectorXd& inputs,
                                    const learn::ltl::LossOptions& options) {
    layout_.Bind(learned, inputs, &trace_);
    return evaluator_.Evaluate(trace_, options, 0);
  }

 private:
  const train::InputLayout& layout_;
  learn::ltl::Evaluator evaluator_;
  learn::ltl::Trace trace_;
};

using Report = std::function<void(double fraction, const std::string& text)>;

// Trains `model` on the training scenes (all modes but demo), reporting progress up to
// `learn_share`. False if training failed; result->failure then says why.
bool Learn(const RobotConfig& config, const std::vector<train::Example>& train_set,
           const std::vector<train::Example>& test_set, double learn_share, const Report& report,
           train::Model* model, RobotResult* result) {
  const Learning learning = config.mode == RobotMode::kUnconstrained ? Learning::kImitationOnly
                            : config.mode == RobotMode::kAdversarial ? Learning::kAdversarial
                                                                     : Learning::kWithSpec;
  const train::TrainOptions options = TrainingOptions(config.train, learning, config.seed);
  result->training =
      train::Train(model, result->spec, train_set, test_set, options, [&](int epoch, int epochs) {
        report(learn_share * epoch / epochs,
               "epoch " + std::to_string(epoch) + "/" + std::to_string(epochs));
      });
  if (!result->training.failure.empty()) {
    result->failure = result->training.failure;
    return false;
  }
  return true;
}

// The plan for one scene in the learned space: the demonstration itself in the demo mode,
// else the model's rollout, refined against the spec in the refined mode.
Eigen::MatrixXd PlanLearned(const RobotConfig& config, const train::InputLayout& layout,
                            const SceneData& scene, const train::Model& model, double learn_share,
                            const Report& report, RobotResult* result) {
  Eigen::MatrixXd learned = scene.example.demonstration;
  if (config.mode != RobotMode::kDemo) {
    Eigen::MatrixXd weights = model.Weights(scene.example.inputs);
    if (config.mode == RobotMode::kRefined) {
      report(learn_share, "refining");
      const train::RefineOptions refine = RefineOptionsFor(config.refine, config.train);
      const train::RefineReport refined =
          train::Refine(model.dmp(), layout, result->spec, scene.example.inputs,
                        scene.example.demonstration, refine, &weights);
      result->refine_seconds += refined.seconds;
    }
    learned = model.Rollout(scene.example.inputs, weights);
  }
  return learned;
}

// Scene `index` of `count` executed in MuJoCo, recorded to a video when config.video_dir is
// set (with the spec's verdict on the executed path as a caption).
sim::EpisodeResult ExecuteScene(const RobotConfig& config, RobotTask task, const SceneData& scene,
                                const sim::PoseTrajectory& planned, size_t index, size_t count,
                                SpecEvaluator& evaluate) {
  const sim::Scene physics(config.scene, scene.layout, config.carrier);
  if (config.video_dir.empty()) return sim::RunEpisode(physics, planned, config.episode);
  render::EpisodeVideoOptions video;
  video.path =
      (std::filesystem::path(config.video_dir) /
       (count == 1 ? std::string("episode.mp4") : "episode-" + std::to_string(index) + ".mp4"))
          .string();
  video.camera = config.video_camera;
  video.caption = RobotTaskName(task) + " | " + RobotModeName(config.mode) + " | seed " +
                  std::to_string(config.seed);
  video.end_hold_s = 1.0;
  video.verdict = [&](const sim::EpisodeResult& episode) -> std::string {
    if (!episode.motion_completed) return "spec: not evaluated (stopped)";
    const bool ok =
        evaluate(ToLearned(episode.executed), scene.example.inputs, config.train.ltl).satisfied;
    return ok ? "spec: satisfied" : "spec: violated";
  };
  std::filesystem::create_directories(config.video_dir);
  const std::vector<render::Region> regions =
      task == RobotTask::kPour ? render::PourRegions(physics, kPourOverContainerRadiusM)
                               : render::ReachRegions(physics, kReachBowlClearanceM);
  return render::RecordEpisode(physics, planned, config.episode, video, regions);
}

// The spec's verdict on the executed tool path, at the plan's sample period of executed time.
void JudgeExecuted(const RobotConfig& config, const SceneData& scene, SpecEvaluator& evaluate,
                   ExecutedScene* out) {
  if (out->episode.motion_completed) {
    const learn::ltl::Evaluation done =
        evaluate(ToLearned(out->episode.executed), scene.example.inputs, config.train.ltl);
    out->executed_exact = done.exact_loss;
    out->executed_satisfied = done.satisfied;
  } else {
    // The run stopped early: the executed path is incomplete, so it cannot satisfy the spec.
    out->executed_exact = std::numeric_limits<double>::quiet_NaN();
    out->executed_satisfied = false;
  }
}

}  // namespace

std::string RobotModeName(RobotMode mode) {
  return std::string(base::NameOf(kRobotModeNames, mode));
}

RobotMode ParseRobotMode(const std::string& name) {
  if (const base::Named<RobotMode>* entry = base::FindNamed(kRobotModeNames, name)) {
    return entry->value;
  }
  throw base::InputError("unknown robot mode '" + name + "' (expected " +
                         base::OneOfNames(kRobotModeNames) + ")");
}

std::vector<std::pair<std::string, Eigen::Vector3d>> SceneObjects(RobotTask task,
                                                                  const sim::SceneLayout& layout) {
  if (task == RobotTask::kPour) return {{"container", layout.container}};
  return {{"bowl", layout.bowl}, {"green", layout.green_cube}, {"red", layout.red_cube}};
}

RobotResult RunRobot(const RobotConfig& config, const RobotProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  ValidateRobotConfig(config);
  const RobotTask task = ToRobotTask(config.scene.task);
  const train::InputLayout layout = RobotLayout(task);
  RobotResult result;
  result.spec = config.spec.empty() ? DefaultSpec(task) : config.spec;
  SpecEvaluator evaluate(result.spec, layout);

  const Report report = [&](double fraction, const std::string& text) {
    if (progress) progress(fraction, text);
  };
  report(0, "demonstrations");
  const std::vector<SceneData> train_scenes =
      config.demonstrations.empty() ? MakeScenes(config, config.train_scenes, TrainLayoutSeed)
                                    : GivenScenes(config);
  const std::vector<SceneData> test_scenes = MakeScenes(config, config.test_scenes, TestLayoutSeed);
  const std::vector<SceneData>& executed = config.test_scenes > 0 ? test_scenes : train_scenes;

  std::vector<train::Example> train_set, test_set;
  for (const SceneData& scene : train_scenes) train_set.push_back(scene.example);
  for (const SceneData& scene : test_scenes) test_set.push_back(scene.example);
  std::mt19937_64 init_rng = InitialisationRng(config.seed);
  train::Model model(layout, config.dmp, config.hidden, init_rng);
  const double learn_share = config.mode == RobotMode::kDemo ? 0.0 : 0.6;
  if (config.mode != RobotMode::kDemo &&
      !Learn(config, train_set, test_set, learn_share, report, &model, &result)) {
    result.seconds = seconds();
    return result;
  }

  for (size_t i = 0; i < executed.size(); ++i) {
    const SceneData& scene = executed[i];
    ExecutedScene out;
    out.layout_seed = scene.layout_seed;
    out.perception_error_m = scene.perception_error_m;
    out.demonstration = scene.demonstration;
    const Eigen::MatrixXd learned =
        PlanLearned(config, layout, scene, model, learn_share, report, &result);
    out.imitation = train::Imitation<double>(learned, scene.example.demonstration,
                                             config.train.imitation);
    const learn::ltl::Evaluation planned = evaluate(learned, scene.example.inputs, config.train.ltl);
    out.constraint_soft = planned.loss;
    out.constraint_exact = planned.exact_loss;
    out.satisfied = planned.satisfied;
    out.planned.duration_s = config.scene.episode_duration_s;
    // The demo mode executes the demonstration as recorded (not its round trip through the
    // learned space's scaling).
    out.planned.poses =
        config.mode == RobotMode::kDemo ? scene.demonstration.poses : FromLearned(learned);

    report(learn_share + (1 - learn_share) * i / executed.size(),
           "executing scene " + std::to_string(i + 1) + "/" + std::to_string(executed.size()));
    out.episode = ExecuteScene(config, task, scene, out.planned, i, executed.size(), evaluate);
    JudgeExecuted(config, scene, evaluate, &out);
    result.executed.push_back(std::move(out));
  }
  result.seconds = seconds();
  return result;
}

}  // namespace ltldmp::experiments::robot
