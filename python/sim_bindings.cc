// ltldmp._ltldmp.sim: whole episodes as `ltldmp sim` runs them (experiments/sim_episode.h), the
// scripted demonstrations of `ltldmp demo`, trajectory files, and the step-wise Episode that
// ltldmp.sim.PourEnv / ReachEnv (python/ltldmp/sim.py) are built on (sim/tasks/
// stepped_episode.h). Long calls release the GIL.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "base/check.h"
#include "base/input_error.h"
#include "base/name_table.h"
#include "experiments/episode_metrics.h"
#include "experiments/episode_recording.h"
#include "experiments/robot/scene_config.h"
#include "experiments/sim_episode.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/json_values.h"
#include "render/renderer.h"
#include "robomimic/dataset.h"
#include "sim/data_dir.h"
#include "sim/mujoco_model.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/stepped_episode.h"
#include "sim/tasks/trajectory_io.h"

namespace ltldmp::python {
namespace {

// Runs `work` without the GIL (episodes, scenes and files take long); its exceptions become
// Python's in python/errors.h, once for the whole module.
template <typename Work>
auto WithoutGil(Work&& work) -> decltype(work()) {
  py::gil_scoped_release release;
  return work();
}

sim::Carrier ParseCarrier(const std::string& name) {
  return base::ValueOf(sim::kCarrierNames, name, "carrier");
}

std::uint64_t ParseSeed(long long seed) {
  if (seed < 0)
    throw py::value_error("seed: expected an integer >= 0, got " + std::to_string(seed));
  return static_cast<std::uint64_t>(seed);
}

// A (T, 6) float64 array of tool poses as a trajectory over `duration_s`.
sim::PoseTrajectory TrajectoryFrom(const py::handle& poses_in, double duration_s) {
  const py::array_t<double> poses = AsFloat64(poses_in, "trajectory");
  if (poses.ndim() != 2 || poses.shape(1) != 6 || poses.shape(0) < 2) {
    throw py::value_error(
        "trajectory: expected shape (T, 6) with T >= 2 (x, y, z, roll, pitch, yaw per sample, "
        "torso frame), got " +
        ShapeText(poses));
  }
  CheckFinite(poses, "trajectory");
  if (!(std::isfinite(duration_s) && duration_s > 0)) {
    throw py::value_error("duration_s: expected a time > 0 s, got " + std::to_string(duration_s));
  }
  sim::PoseTrajectory trajectory;
  trajectory.duration_s = duration_s;
  trajectory.poses = MatrixAt(poses, 0);
  return trajectory;
}

py::array_t<double> ArrayOf(const Eigen::MatrixXd& matrix) {
  py::array_t<double> out = NewArray({matrix.rows(), matrix.cols()});
  StoreMatrix(matrix, 0, &out);
  return out;
}

py::array_t<double> ArrayOf(const Eigen::VectorXd& vector) {
  py::array_t<double> out = NewArray({vector.size()});
  StoreVector(vector, 0, &out);
  return out;
}

// run_episode / render_episode: the `ltldmp sim` episode as a dict, built from the C++ result
// (no text in between, so no locale can change a number): the keys of `ltldmp sim --json`
// (experiments::EpisodeSummary) plus the executed path and tracking errors, of which the JSON
// has only the maximum.
py::dict RunEpisode(const std::string& scene_path, const py::object& poses,
                    const std::string& csv_path, double duration_s, long long seed,
                    const std::string& carrier, const std::string& controller, double hold_s,
                    const std::string& video, const std::string& camera,
                    const std::string& execution) {
  experiments::SimEpisodeArgs args;
  args.execution = base::ValueOf(sim::kTimingNames, execution, "execution");
  args.scene_path = scene_path;
  args.seed = ParseSeed(seed);
  args.carrier = ParseCarrier(carrier);
  args.controller = base::ValueOf(sim::kArmControlNames, controller, "controller");
  args.hold_s = hold_s;
  args.video_path = video;
  args.camera = camera;
  std::optional<sim::PoseTrajectory> given;
  if (csv_path.empty()) {
    given = TrajectoryFrom(poses, duration_s);
    args.trajectory_path = "trajectory";  // names it in the video's caption
  } else {
    args.trajectory_path = csv_path;
  }
  const experiments::SimEpisode episode =
      WithoutGil([&] { return experiments::RunSimEpisode(args, given ? &*given : nullptr); });
  experiments::EpisodeRecord record;
  record.result = &episode.result;
  record.spec = &episode.spec;
  record.layout = &episode.layout;
  record.trajectory = &episode.trajectory;
  record.carrier = args.carrier;
  py::dict result = ToPython(experiments::EpisodeSummary(record)).cast<py::dict>();
  Eigen::VectorXd errors(static_cast<Eigen::Index>(episode.result.tracking_error_m.size()));
  for (Eigen::Index i = 0; i < errors.size(); ++i) {
    errors(i) = episode.result.tracking_error_m[static_cast<size_t>(i)];
  }
  result["executed"] = ArrayOf(episode.result.executed);
  result["tracking_error_m"] = ArrayOf(errors);
  return result;
}

py::tuple Demonstration(const std::string& scene_path, long long seed, const std::string& style) {
  const std::uint64_t layout_seed = ParseSeed(seed);
  const sim::PourStyle pour_style = base::ValueOf(sim::kPourStyleNames, style, "style");
  const sim::PoseTrajectory demo =
      WithoutGil([&] { return experiments::DemonstrationOf(scene_path, layout_seed, pour_style); });
  return py::make_tuple(ArrayOf(demo.poses), demo.duration_s);
}

py::dict SceneSummary(const std::string& scene_path) {
  const sim::SceneSpec spec =
      WithoutGil([&] { return experiments::robot::LoadSceneConfig(scene_path); });
  py::dict summary;
  summary["task"] = sim::TaskName(spec.task);
  summary["episode_duration_s"] = spec.episode_duration_s;
  summary["episode_samples"] = spec.episode_samples;
  summary["timestep_s"] = spec.timestep_s;
  if (spec.task == sim::Task::kPour) summary["ball_count"] = spec.pour.ball_count;
  return summary;
}

void WriteCsv(const std::string& path, const py::object& poses, double duration_s) {
  const sim::PoseTrajectory trajectory = TrajectoryFrom(poses, duration_s);
  WithoutGil([&] { sim::WriteTrajectoryCsv(trajectory, path); });
}

py::tuple ReadCsv(const std::string& path) {
  const sim::PoseTrajectory trajectory = WithoutGil([&] { return sim::ReadTrajectoryCsv(path); });
  return py::make_tuple(ArrayOf(trajectory.poses), trajectory.duration_s);
}

// The step-wise episode behind PourEnv / ReachEnv: owns the scene of the current seed (rebuilt
// when reset() is given another seed), its SteppedEpisode and, once render() was called, a
// Renderer of that scene.
//
// Every call either completes or raises with the object as it was before it (strong guarantee),
// so the Python object is never left half-built: scene_ and episode_ are set in the constructor
// and only ever replaced by a scene and an episode that were fully made and reset. The one
// exception is render(), which may drop its cached renderer (rebuilt by the next call).
class PyEpisode {
 public:
  // `seed`: a layout seed, checked by ltldmp.sim (non-negative integers below 2^64).
  PyEpisode(const std::string& scene_path, std::uint64_t seed, const std::string& carrier,
            double control_period_s, double settle_s)
      : carrier_(ParseCarrier(carrier)), seed_(seed) {
    options_.control_period_s = control_period_s;
    options_.settle_s = settle_s;
    WithoutGil([&] {
      options_.Validate();
      spec_ = experiments::robot::LoadSceneConfig(scene_path);
      scene_ = MakeScene(seed_);
      episode_ = std::make_unique<sim::SteppedEpisode>(*scene_, options_);
    });
  }

  // A new seed: the scene of that seed and an episode of it are made and reset aside, and
  // replace the current ones only if all of that succeeded. The same seed: the episode resets
  // itself, which also leaves it unchanged if it throws (SteppedEpisode::Reset).
  void Reset(const std::optional<std::uint64_t>& seed) {
    const std::uint64_t next = seed ? *seed : seed_;
    WithoutGil([&] {
      std::unique_ptr<sim::Scene> scene;
      std::unique_ptr<sim::SteppedEpisode> episode;
      try {
        if (next == seed_) {
          Episode().Reset();
          return;
        }
        scene = MakeScene(next);
        episode = std::make_unique<sim::SteppedEpisode>(*scene, options_);
        episode->Reset();
      } catch (const sim::MujocoError& e) {
        throw sim::MujocoError("reset(seed=" + std::to_string(next) + "): " + e.what() +
                               "; the environment is unchanged (still seed " +
                               std::to_string(seed_) + ")");
      }
      // Nothing below throws. The renderer and the old episode refer to the old scene, so
      // they go first.
      renderer_.reset();
      episode_ = std::move(episode);
      scene_ = std::move(scene);
      seed_ = next;
    });
  }

  py::dict Step(const py::handle& target_in) {
    const py::array_t<double> target = AsFloat64(target_in, "action");
    if (target.ndim() != 1 || target.shape(0) != 6) {
      throw py::value_error(
          "action: expected a tool pose of shape (6,) (x, y, z in m, roll, pitch, yaw in rad, "
          "torso frame), got " +
          ShapeText(target));
    }
    CheckFinite(target, "action");
    const sim::XyzRpy pose = VectorAt(target, 0);
    Ready();
    const sim::StepOutcome outcome = WithoutGil([&] { return Episode().Step(pose); });
    py::dict d;
    d["ok"] = outcome.ok;
    d["stop_reason"] =
        outcome.ok ? py::object(py::none()) : py::object(py::str(outcome.stop_reason));
    d["tool"] = ArrayOf(Eigen::VectorXd(outcome.tool));
    d["tracking_error_m"] = outcome.tracking_error_m;
    d["saturated_steps"] = outcome.saturated_steps;
    d["ik_converged"] = outcome.ik_converged;
    d["issues"] = ToPython(experiments::IssuesJson(outcome.issues));
    return d;
  }

  py::array_t<double> ToolPose() const { return ArrayOf(Eigen::VectorXd(Ready().ToolPose())); }

  // The simulator state robomimic's `states` hold (experiments::SimulatorState).
  py::array_t<double> State() const {
    const std::vector<double> state =
        experiments::SimulatorState(Episode().scene().model(), Ready().data());
    py::array_t<double> out(static_cast<py::ssize_t>(state.size()));
    std::copy(state.begin(), state.end(), out.mutable_data());
    return out;
  }

  // What each part of State() is: name -> size, in order.
  py::dict StateLayout() const {
    const mjModel& model = Episode().scene().model();
    py::dict d;
    d["time"] = 1;
    d["qpos"] = model.nq;
    d["qvel"] = model.nv;
    d["act"] = model.na;
    d["mocap_pos"] = 3 * model.nmocap;
    d["mocap_quat"] = 4 * model.nmocap;
    return d;
  }
  double Time() const { return Ready().time_s(); }
  int Steps() const { return Episode().steps(); }
  bool Stopped() const { return Episode().stopped(); }
  double ControlPeriod() const { return Episode().control_period_s(); }
  long PhysicsSteps() const { return Episode().physics_steps_per_step(); }
  std::string Task() const { return sim::TaskName(spec_.task); }
  std::string Carrier() const { return std::string(base::NameOf(sim::kCarrierNames, carrier_)); }
  std::uint64_t Seed() const { return seed_; }
  int EpisodeSamples() const { return spec_.episode_samples; }
  double EpisodeDuration() const { return spec_.episode_duration_s; }

  py::dict Metrics() const {
    sim::EpisodeResult so_far;
    if (spec_.task == sim::Task::kPour) {
      so_far.pour = Ready().Pour();
    } else {
      so_far.reach = Ready().Reach();
    }
    return ToPython(experiments::TaskMetrics(spec_.task, so_far)).cast<py::dict>();
  }

  // Pour: the balls still in flight (SteppedEpisode::LivePour), which Metrics() counts as
  // spilled; a pour is over when no ball is in the cup and none in flight.
  int BallsInFlight() const { return Ready().LivePour().balls_in_flight; }

  // The scene's offscreen buffer (offwidth, offheight: the largest image render() can make)
  // and its cameras, for the environments' constructor checks.
  py::tuple OffscreenSize() const {
    const mjModel& model = Episode().scene().model();
    return py::make_tuple(model.vis.global.offwidth, model.vis.global.offheight);
  }
  std::vector<std::string> CameraNames() const {
    return render::CameraNames(Episode().scene().model());
  }

  py::dict Layout() const {
    const sim::SceneLayout& layout = Episode().scene().layout();
    py::dict d;
    d["seed"] = layout.seed;
    d["start"] = ArrayOf(Eigen::VectorXd(layout.left_start));
    if (spec_.task == sim::Task::kPour) {
      d["container"] = ArrayOf(Eigen::VectorXd(layout.container));
      d["right_hold"] = ArrayOf(Eigen::VectorXd(layout.right_hold));
      d["ball_count"] = spec_.pour.ball_count;
      d["container_inner_size"] = ArrayOf(Eigen::VectorXd(spec_.pour.container_inner_size));
      d["pour_roll_rad"] = spec_.pour.pour_roll_rad;
    } else {
      d["red_cube"] = ArrayOf(Eigen::VectorXd(layout.red_cube));
      d["bowl"] = ArrayOf(Eigen::VectorXd(layout.bowl));
      d["green_cube"] = ArrayOf(Eigen::VectorXd(layout.green_cube));
      d["bowl_radius_m"] = spec_.reach.bowl_radius_m;
      d["reach_tolerance_m"] = spec_.reach.reach_tolerance_m;
    }
    return d;
  }

  py::array_t<std::uint8_t> Render(const std::string& camera, int width, int height) {
    const render::Frame frame = WithoutGil([&] {
      const mjData& data = Ready().data();
      if (!renderer_ || renderer_->options().width != width ||
          renderer_->options().height != height) {
        // Its context goes before the next one is made; if making that one throws (a size
        // beyond the scene's offscreen buffer), the next render() makes one again.
        renderer_.reset();
        render::RenderOptions options;
        options.width = width;
        options.height = height;
        options.depth = false;
        renderer_ = std::make_unique<render::Renderer>(Episode().scene().model(), options);
      }
      renderer_->MakeCurrent();  // another environment's renderer may have been used since
      return renderer_->Render(data, camera);
    });
    py::array_t<std::uint8_t> image({static_cast<py::ssize_t>(frame.height),
                                     static_cast<py::ssize_t>(frame.width),
                                     static_cast<py::ssize_t>(3)});
    std::copy(frame.rgb.begin(), frame.rgb.end(), image.mutable_data());
    return image;
  }

 private:
  std::unique_ptr<sim::Scene> MakeScene(std::uint64_t seed) const {
    return std::make_unique<sim::Scene>(spec_, sim::SampleLayout(spec_, seed), carrier_);
  }

  // The episode of the current scene; set by the constructor and never null afterwards (a
  // failed reset keeps the old one).
  const sim::SteppedEpisode& Episode() const {
    LTLDMP_DEMAND(episode_ != nullptr);
    return *episode_;
  }
  sim::SteppedEpisode& Episode() {
    return const_cast<sim::SteppedEpisode&>(std::as_const(*this).Episode());
  }

  // The episode, once reset() has made its state; before, a usage error (RuntimeError) that
  // names the Python call to make.
  const sim::SteppedEpisode& Ready() const {
    if (!Episode().has_state()) {
      throw base::UsageError("the environment has no state yet: call reset() first");
    }
    return Episode();
  }

  sim::Carrier carrier_;
  std::uint64_t seed_;
  sim::SteppedEpisodeOptions options_;
  sim::SceneSpec spec_;
  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::SteppedEpisode> episode_;
  std::unique_ptr<render::Renderer> renderer_;
};

// --- robomimic HDF5 files (robomimic/dataset.h) ------------------------------------------

std::vector<std::size_t> ShapeOf(const py::array& array) {
  std::vector<std::size_t> shape;
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    shape.push_back(static_cast<std::size_t>(array.shape(i)));
  }
  return shape;
}

robomimic::FloatArray FloatArrayOf(const py::handle& object, const std::string& name) {
  const auto array = py::array_t<double, py::array::c_style>::ensure(AsFloat64(object, name));
  if (array.ndim() < 1) throw py::value_error(name + ": expected an array with a sample axis");
  robomimic::FloatArray out;
  out.shape = ShapeOf(array);
  out.values.assign(array.data(), array.data() + array.size());
  return out;
}

robomimic::ByteArray ByteArrayOf(const py::handle& object, const std::string& name) {
  const py::array given = py::reinterpret_borrow<py::array>(object);
  if (!py::isinstance<py::array>(object) || !given.dtype().is(py::dtype::of<std::uint8_t>())) {
    throw py::value_error(name + ": expected a uint8 array of images (N, H, W, 3)");
  }
  const auto array = py::array_t<std::uint8_t, py::array::c_style>::ensure(given);
  robomimic::ByteArray out;
  out.shape = ShapeOf(array);
  out.values.assign(array.data(), array.data() + array.size());
  return out;
}

// obs / next_obs: uint8 arrays are images, everything else numbers.
void ObservationsOf(const py::dict& given, const std::string& name,
                    std::map<std::string, robomimic::FloatArray>* obs,
                    std::map<std::string, robomimic::ByteArray>* images) {
  for (const auto& [key_object, value] : given) {
    const std::string key = py::str(key_object);
    const std::string at = name + "[" + py::repr(key_object).cast<std::string>() + "]";
    if (py::isinstance<py::array>(value) &&
        py::reinterpret_borrow<py::array>(value).dtype().is(py::dtype::of<std::uint8_t>())) {
      (*images)[key] = ByteArrayOf(value, at);
    } else {
      (*obs)[key] = FloatArrayOf(value, at);
    }
  }
}

// A demo from ltldmp.sim.export_hdf5's dict (its keys checked there).
robomimic::Demo DemoOf(const py::dict& episode, const std::string& name) {
  robomimic::Demo demo;
  demo.actions = FloatArrayOf(episode["actions"], name + "['actions']");
  demo.rewards = FloatArrayOf(episode["rewards"], name + "['rewards']").values;
  const robomimic::FloatArray dones = FloatArrayOf(episode["dones"], name + "['dones']");
  for (double done : dones.values) demo.dones.push_back(static_cast<std::int64_t>(done));
  for (std::size_t i = 0; i < dones.values.size(); ++i) {
    if (dones.values[i] != 0 && dones.values[i] != 1) {
      throw py::value_error(name + "['dones']: expected 0 or 1 (or booleans), got " +
                            std::to_string(dones.values[i]) + " at index " + std::to_string(i));
    }
  }
  demo.states = FloatArrayOf(episode["states"], name + "['states']");
  ObservationsOf(episode["obs"].cast<py::dict>(), name + "['obs']", &demo.obs, &demo.images);
  if (episode.contains("next_obs") && !episode["next_obs"].is_none()) {
    ObservationsOf(episode["next_obs"].cast<py::dict>(), name + "['next_obs']", &demo.next_obs,
                   &demo.next_images);
  }
  if (episode.contains("attributes")) {
    for (const auto& [key, value] : episode["attributes"].cast<py::dict>()) {
      demo.attributes[py::str(key)] = value.cast<std::int64_t>();
    }
  }
  return demo;
}

void ExportHdf5(const std::string& path, const std::string& env_args, const py::list& episodes,
                double valid_fraction, bool overwrite) {
  robomimic::Dataset dataset;
  dataset.env_args = env_args;
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    dataset.demos.push_back(
        DemoOf(episodes[i].cast<py::dict>(), "episodes[" + std::to_string(i) + "]"));
  }
  robomimic::SplitTrainValid(valid_fraction, &dataset);
  WithoutGil([&] { robomimic::WriteDataset(path, dataset, overwrite); });
}

py::array_t<double> ArrayOf(const robomimic::FloatArray& array) {
  std::vector<py::ssize_t> shape(array.shape.begin(), array.shape.end());
  py::array_t<double> out(shape);
  std::copy(array.values.begin(), array.values.end(), out.mutable_data());
  return out;
}

py::array_t<std::uint8_t> ArrayOf(const robomimic::ByteArray& array) {
  std::vector<py::ssize_t> shape(array.shape.begin(), array.shape.end());
  py::array_t<std::uint8_t> out(shape);
  std::copy(array.values.begin(), array.values.end(), out.mutable_data());
  return out;
}

py::dict ObservationsDict(const std::map<std::string, robomimic::FloatArray>& obs,
                          const std::map<std::string, robomimic::ByteArray>& images) {
  py::dict d;
  for (const auto& [key, array] : obs) d[py::str(key)] = ArrayOf(array);
  for (const auto& [key, array] : images) d[py::str(key)] = ArrayOf(array);
  return d;
}

py::dict LoadHdf5(const std::string& path) {
  const robomimic::Dataset dataset = WithoutGil([&] { return robomimic::ReadDataset(path); });
  py::list demos;
  for (const robomimic::Demo& demo : dataset.demos) {
    py::dict d;
    d["name"] = demo.name;
    d["obs"] = ObservationsDict(demo.obs, demo.images);
    d["next_obs"] = demo.next_obs.empty() && demo.next_images.empty()
                        ? py::object(py::none())
                        : py::object(ObservationsDict(demo.next_obs, demo.next_images));
    d["actions"] = ArrayOf(demo.actions);
    robomimic::FloatArray rewards;
    rewards.shape = {demo.rewards.size()};
    rewards.values = demo.rewards;
    d["rewards"] = demo.rewards.empty() ? py::object(py::none()) : py::object(ArrayOf(rewards));
    if (demo.dones.empty()) {
      d["dones"] = py::none();
    } else {
      py::array_t<std::int64_t> dones(static_cast<py::ssize_t>(demo.dones.size()));
      std::copy(demo.dones.begin(), demo.dones.end(), dones.mutable_data());
      d["dones"] = dones;
    }
    d["states"] = demo.states.values.empty() && demo.states.shape.empty()
                      ? py::object(py::none())
                      : py::object(ArrayOf(demo.states));
    py::dict attributes;
    for (const auto& [key, value] : demo.attributes) attributes[py::str(key)] = value;
    d["attributes"] = attributes;
    demos.append(d);
  }
  py::dict result;
  result["env_args"] = dataset.env_args;
  result["demos"] = demos;
  result["train"] = dataset.train;
  result["valid"] = dataset.valid;
  return result;
}

// The file's demonstrations for a scene (what the robot kind's `demonstrations` setting trains
// on): [(name, layout_seed, poses (T, 6), duration_s)].
py::list Hdf5Demonstrations(const std::string& path, const std::string& scene_path) {
  const std::vector<experiments::DatasetDemonstration> demos = WithoutGil([&] {
    const sim::SceneSpec spec = experiments::robot::LoadSceneConfig(scene_path);
    return experiments::DemonstrationsOf(robomimic::ReadDataset(path), spec, path);
  });
  py::list out;
  for (const experiments::DatasetDemonstration& demo : demos) {
    out.append(py::make_tuple(demo.name, demo.layout_seed, ArrayOf(demo.trajectory.poses),
                              demo.trajectory.duration_s));
  }
  return out;
}

}  // namespace

void BindSim(py::module_& m) {
  m.def(
      "data_dir", [] { return WithoutGil([] { return sim::DataDir().string(); }); },
      "ltldmp's data folder (scenes/, models/) as sim/data_dir.h finds it: $LTLDMP_DATA_DIR, "
      "else share/ltldmp above this module (installed or in the build tree). ValueError naming "
      "the places looked in when there is none.");
  m.def("_run_episode", &RunEpisode, py::arg("scene"), py::arg("poses"), py::arg("csv_path"),
        py::arg("duration_s"), py::arg("seed"), py::arg("carrier"), py::arg("controller"),
        py::arg("hold_s"), py::arg("video"), py::arg("camera"), py::arg("execution"),
        "The episode of `ltldmp sim` as a dict: the keys of --json plus executed (T, 6) and "
        "tracking_error_m (T,). Use ltldmp.sim.run_episode.");
  m.def("_demonstration", &Demonstration, py::arg("scene"), py::arg("seed"), py::arg("style"),
        "The scripted demonstration of `ltldmp demo`: (poses (T, 6), duration_s).");
  m.def("_scene_summary", &SceneSummary, py::arg("scene"),
        "task, episode_duration_s, episode_samples, timestep_s (and ball_count) of a scene file.");
  m.def("_write_trajectory_csv", &WriteCsv, py::arg("path"), py::arg("poses"),
        py::arg("duration_s"));
  m.def("_read_trajectory_csv", &ReadCsv, py::arg("path"));
  m.def("_export_hdf5", &ExportHdf5, py::arg("path"), py::arg("env_args"), py::arg("episodes"),
        py::arg("valid_fraction"), py::arg("overwrite"),
        "Writes episodes as a robomimic HDF5 file (robomimic/dataset.h). Use "
        "ltldmp.sim.export_hdf5.");
  m.def("_load_hdf5", &LoadHdf5, py::arg("path"),
        "Reads a robomimic HDF5 file. Use ltldmp.sim.load_hdf5.");
  m.def("_hdf5_demonstrations", &Hdf5Demonstrations, py::arg("path"), py::arg("scene"),
        "The demonstrations the robot kind trains on from a robomimic HDF5 file.");

  py::class_<PyEpisode>(m, "_Episode",
                        "The step-wise episode (sim/tasks/stepped_episode.h) behind PourEnv and "
                        "ReachEnv.")
      .def(py::init<const std::string&, std::uint64_t, const std::string&, double, double>(),
           py::arg("scene"), py::arg("seed"), py::arg("carrier"), py::arg("control_period_s"),
           py::arg("settle_s"))
      .def("reset", &PyEpisode::Reset, py::arg("seed") = py::none())
      .def("step", &PyEpisode::Step, py::arg("target"))
      .def("tool_pose", &PyEpisode::ToolPose)
      .def("state", &PyEpisode::State)
      .def("state_layout", &PyEpisode::StateLayout)
      .def("metrics", &PyEpisode::Metrics)
      .def("layout", &PyEpisode::Layout)
      .def("balls_in_flight", &PyEpisode::BallsInFlight)
      .def("camera_names", &PyEpisode::CameraNames)
      .def_property_readonly("offscreen_size", &PyEpisode::OffscreenSize)
      .def("render", &PyEpisode::Render, py::arg("camera"), py::arg("width"), py::arg("height"))
      .def_property_readonly("time_s", &PyEpisode::Time)
      .def_property_readonly("steps", &PyEpisode::Steps)
      .def_property_readonly("stopped", &PyEpisode::Stopped)
      .def_property_readonly("control_period_s", &PyEpisode::ControlPeriod)
      .def_property_readonly("physics_steps_per_step", &PyEpisode::PhysicsSteps)
      .def_property_readonly("task", &PyEpisode::Task)
      .def_property_readonly("carrier", &PyEpisode::Carrier)
      .def_property_readonly("seed", &PyEpisode::Seed)
      .def_property_readonly("episode_samples", &PyEpisode::EpisodeSamples)
      .def_property_readonly("episode_duration_s", &PyEpisode::EpisodeDuration);
}

}  // namespace ltldmp::python
