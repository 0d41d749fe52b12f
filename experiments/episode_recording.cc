#include "experiments/episode_recording.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <utility>

#include "base/build_info.h"
#include "base/check.h"
#include "base/name_table.h"
#include "experiments/json_output.h"
#include "render/renderer.h"

namespace ltldmp::experiments {
namespace {

// The observation of the environments (python/ltldmp/sim.py, _observation), key by key.
struct Observer {
  const sim::Scene& scene;
  const sim::SteppedEpisode& episode;
  double period_s;

  void Observe(const sim::XyzRpy& tool, const sim::XyzRpy& previous,
               std::vector<std::vector<double>>* out) const {
    const sim::SceneLayout& layout = scene.layout();
    auto put = [&](std::size_t key, std::initializer_list<double> values) {
      (*out)[key].insert((*out)[key].end(), values);
    };
    auto put_vector = [&](std::size_t key, const Eigen::Vector3d& v) {
      put(key, {v(0), v(1), v(2)});
    };
    put(0, {tool(0), tool(1), tool(2), tool(3), tool(4), tool(5)});
    const Eigen::Vector3d velocity = (tool.head<3>() - previous.head<3>()) / period_s;
    put_vector(1, velocity);
    if (scene.spec().task == sim::Task::kPour) {
      put_vector(2, layout.container);
      const sim::PourMetrics pour = episode.Pour();
      const double total = pour.balls_total;
      put(3,
          {pour.balls_in_cup / total, pour.balls_in_container / total, pour.balls_spilled / total});
    } else {
      put_vector(2, layout.red_cube);
      put_vector(3, layout.bowl);
      put_vector(4, layout.green_cube);
    }
  }

  // The pour's reward is a difference of this between steps; the reach's is of the state.
  double PourScore() const {
    const sim::PourMetrics pour = episode.Pour();
    return pour.balls_in_container - pour.balls_spilled;
  }

  double ReachReward(const sim::XyzRpy& tool) const {
    const sim::SceneLayout& layout = scene.layout();
    double reward = -(tool.head<3>() - layout.red_cube).norm();
    if ((tool.head<3>() - layout.bowl).norm() < scene.spec().reach.bowl_radius_m) reward -= 1.0;
    return reward;
  }
};

robomimic::FloatArray Rows(std::vector<double> values, std::size_t rows, std::size_t width) {
  robomimic::FloatArray array;
  array.shape = width == 0 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, width};
  array.values = std::move(values);
  return array;
}

// Rows [first, first + count) of a row-major array of `width` values per row.
template <typename T>
std::vector<T> Slice(const std::vector<T>& values, std::size_t width, std::size_t first,
                     std::size_t count) {
  return std::vector<T>(values.begin() + static_cast<std::ptrdiff_t>(first * width),
                        values.begin() + static_cast<std::ptrdiff_t>((first + count) * width));
}

}  // namespace

std::vector<std::pair<std::string, int>> ObservationKeys(sim::Task task) {
  if (task == sim::Task::kPour) {
    return {{"tool_pose", 6}, {"tool_velocity", 3}, {"container", 3}, {"ball_fractions", 3}};
  }
  return {{"tool_pose", 6}, {"tool_velocity", 3}, {"red_cube", 3}, {"bowl", 3}, {"green_cube", 3}};
}

int StateSize(const mjModel& model) {
  return 1 + model.nq + model.nv + model.na + 3 * model.nmocap + 4 * model.nmocap;
}

std::vector<double> SimulatorState(const mjModel& model, const mjData& data) {
  std::vector<double> state;
  state.reserve(static_cast<std::size_t>(StateSize(model)));
  state.push_back(data.time);
  state.insert(state.end(), data.qpos, data.qpos + model.nq);
  state.insert(state.end(), data.qvel, data.qvel + model.nv);
  state.insert(state.end(), data.act, data.act + model.na);
  state.insert(state.end(), data.mocap_pos, data.mocap_pos + 3 * model.nmocap);
  state.insert(state.end(), data.mocap_quat, data.mocap_quat + 4 * model.nmocap);
  return state;
}

void RecordOptions::Validate() const {
  stepping.Validate();
  if (!(std::isfinite(hold_s) && hold_s >= 0)) {
    throw base::InputError("hold_s: expected a time >= 0 s, got " + std::to_string(hold_s));
  }
  if (!camera.empty() && (image_width < 1 || image_height < 1)) {
    throw base::InputError("image size: expected width and height >= 1, got " +
                           std::to_string(image_width) + "x" + std::to_string(image_height));
  }
}

robomimic::Demo RecordTrajectory(const sim::Scene& scene, const sim::PoseTrajectory& trajectory,
                                 const RecordOptions& options) {
  options.Validate();
  const Eigen::Index samples = trajectory.poses.rows();
  if (samples < 2 || trajectory.poses.cols() != 6) {
    throw base::InputError("trajectory: expected T x 6 tool poses with T >= 2, got " +
                           std::to_string(samples) + " x " +
                           std::to_string(trajectory.poses.cols()));
  }
  if (!trajectory.poses.allFinite()) {
    throw base::InputError("trajectory: expected finite poses");
  }
  sim::SteppedEpisode episode(scene, options.stepping);
  const double period = episode.control_period_s();
  const long hold_steps = std::lround(options.hold_s / period);
  std::unique_ptr<render::Renderer> renderer;
  if (!options.camera.empty()) {
    render::RenderOptions render_options;
    render_options.width = options.image_width;
    render_options.height = options.image_height;
    render_options.depth = false;
    renderer = std::make_unique<render::Renderer>(scene.model(), render_options);
  }
  episode.Reset();

  const std::vector<std::pair<std::string, int>> keys = ObservationKeys(scene.spec().task);
  const Observer observer{scene, episode, period};
  std::vector<std::vector<double>> obs(keys.size());  // N + 1 rows each
  std::vector<double> actions, rewards, states;
  std::vector<std::int64_t> dones;
  std::vector<std::uint8_t> frames;
  const int state_size = StateSize(scene.model());
  auto record_state = [&] {
    const std::vector<double> state = SimulatorState(scene.model(), episode.data());
    states.insert(states.end(), state.begin(), state.end());
  };
  auto record_frame = [&] {
    if (!renderer) return;
    renderer->MakeCurrent();
    const render::Frame frame = renderer->Render(episode.data(), options.camera);
    frames.insert(frames.end(), frame.rgb.begin(), frame.rgb.end());
  };

  sim::XyzRpy previous = episode.ToolPose();
  observer.Observe(previous, previous, &obs);
  record_frame();
  double score = scene.spec().task == sim::Task::kPour ? observer.PourScore() : 0;
  const long steps = samples + hold_steps;
  for (long step = 0; step < steps; ++step) {
    const sim::XyzRpy target = trajectory.poses.row(std::min<Eigen::Index>(step, samples - 1));
    record_state();
    const sim::StepOutcome outcome = episode.Step(target);
    actions.insert(actions.end(), target.data(), target.data() + 6);
    const sim::XyzRpy tool = episode.ToolPose();
    observer.Observe(tool, previous, &obs);
    previous = tool;
    if (scene.spec().task == sim::Task::kPour) {
      const double now = observer.PourScore();
      rewards.push_back(now - score);
      score = now;
    } else {
      rewards.push_back(observer.ReachReward(tool));
    }
    const bool last = !outcome.ok || step + 1 == steps;
    dones.push_back(last ? 1 : 0);
    record_frame();
    if (last) break;
  }

  const std::size_t n = rewards.size();
  robomimic::Demo demo;
  demo.actions = Rows(std::move(actions), n, 6);
  demo.rewards = std::move(rewards);
  demo.dones = std::move(dones);
  demo.states = Rows(std::move(states), n, static_cast<std::size_t>(state_size));
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::size_t width = static_cast<std::size_t>(keys[k].second);
    demo.obs[keys[k].first] = Rows(Slice(obs[k], width, 0, n), n, width);
    demo.next_obs[keys[k].first] = Rows(Slice(obs[k], width, 1, n), n, width);
  }
  if (renderer) {
    const std::size_t frame_size =
        static_cast<std::size_t>(options.image_width) * options.image_height * 3;
    robomimic::ByteArray images;
    images.shape = {n, static_cast<std::size_t>(options.image_height),
                    static_cast<std::size_t>(options.image_width), 3};
    images.values = Slice(frames, frame_size, 0, n);
    robomimic::ByteArray next_images = images;
    next_images.values = Slice(frames, frame_size, 1, n);
    demo.images[options.camera + "_image"] = std::move(images);
    demo.next_images[options.camera + "_image"] = std::move(next_images);
  }
  demo.attributes["layout_seed"] = static_cast<std::int64_t>(scene.layout().seed);
  demo.attributes["plan_samples"] = static_cast<std::int64_t>(samples);
  return demo;
}

std::string EnvArgsJson(const sim::SceneSpec& spec, const std::string& scene_path,
                        sim::Carrier carrier, const RecordOptions& options,
                        const sim::Scene& example) {
  const sim::SteppedEpisode episode(example, options.stepping);
  const mjModel& model = example.model();
  JsonArray observation;
  for (const auto& [key, size] : ObservationKeys(spec.task)) {
    observation.push_back(JsonObject{{"key", key}, {"size", size}});
  }
  const JsonObject state = {{"time", 1},
                            {"qpos", model.nq},
                            {"qvel", model.nv},
                            {"act", model.na},
                            {"mocap_pos", 3 * model.nmocap},
                            {"mocap_quat", 4 * model.nmocap}};
  const JsonObject env_kwargs = {
      {"scene", scene_path},
      {"carrier", std::string(base::NameOf(sim::kCarrierNames, carrier))},
      {"control_period_s", episode.control_period_s()},
      {"settle_s", options.stepping.settle_s}};
  const JsonObject env_args = {{"env_name", sim::TaskName(spec.task)},
                               {"type", 2},
                               {"env_kwargs", env_kwargs},
                               {"ltldmp", JsonObject{{"version", base::ThisBuild().version},
                                                     {"observation", observation},
                                                     {"state", state},
                                                     {"hold_s", options.hold_s}}}};
  return FormatJson(env_args);
}

std::vector<DatasetDemonstration> DemonstrationsOf(const robomimic::Dataset& dataset,
                                                   const sim::SceneSpec& spec,
                                                   const std::string& path) {
  const std::set<std::string> train(dataset.train.begin(), dataset.train.end());
  const bool masked = !dataset.train.empty() || !dataset.valid.empty();
  const std::string other = spec.task == sim::Task::kPour ? "red_cube" : "container";
  std::vector<DatasetDemonstration> demonstrations;
  for (const robomimic::Demo& demo : dataset.demos) {
    if (masked && train.count(demo.name) == 0) continue;
    const std::string where = path + ": data/" + demo.name;
    if (demo.obs.count(other) != 0) {
      throw base::InputError(where + "/obs/" + other + ": an observation of the " +
                             (spec.task == sim::Task::kPour ? "reach" : "pour") +
                             " task, but the scene is a " + sim::TaskName(spec.task) + " scene");
    }
    if (demo.actions.shape.size() != 2 || demo.actions.shape[1] != 6) {
      throw base::InputError(where +
                             "/actions: expected N x 6 tool poses (x, y, z, roll, pitch, "
                             "yaw, torso frame), got " +
                             std::to_string(demo.actions.shape[1]) + " columns");
    }
    const auto seed = demo.attributes.find("layout_seed");
    if (seed == demo.attributes.end() || seed->second < 0) {
      throw base::InputError(where +
                             ": expected the attribute layout_seed (the scene layout's "
                             "seed, an integer >= 0; ltldmp record writes it)");
    }
    std::size_t samples = demo.samples();
    if (const auto plan = demo.attributes.find("plan_samples"); plan != demo.attributes.end()) {
      if (plan->second < 2 || static_cast<std::size_t>(plan->second) > demo.samples()) {
        throw base::InputError(where + ": attribute plan_samples is " +
                               std::to_string(plan->second) + ", expected 2 to " +
                               std::to_string(demo.samples()) + " (the rows of actions)");
      }
      samples = static_cast<std::size_t>(plan->second);
    }
    if (samples < 2) {
      throw base::InputError(where + "/actions: expected at least 2 samples, got " +
                             std::to_string(samples));
    }
    DatasetDemonstration out;
    out.name = demo.name;
    out.layout_seed = static_cast<std::uint64_t>(seed->second);
    out.trajectory.duration_s = spec.episode_duration_s;
    const int target = spec.episode_samples;
    out.trajectory.poses.resize(target, 6);
    for (int t = 0; t < target; ++t) {
      // Sample t of the scene's grid at the same fraction of the recorded plan.
      const double at = static_cast<double>(t) * static_cast<double>(samples - 1) / (target - 1);
      const std::size_t low = std::min(static_cast<std::size_t>(at), samples - 2);
      const double w = at - static_cast<double>(low);
      for (int c = 0; c < 6; ++c) {
        const double a = demo.actions.row(low)[c];
        const double b = demo.actions.row(low + 1)[c];
        out.trajectory.poses(t, c) = w == 0 ? a : (1 - w) * a + w * b;
      }
    }
    demonstrations.push_back(std::move(out));
  }
  if (demonstrations.empty()) {
    throw base::InputError(path + ": mask/train: lists no demo to train on");
  }
  return demonstrations;
}

}  // namespace ltldmp::experiments
