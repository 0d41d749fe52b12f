// Speed of the simulator (sim/): damped-least-squares IK for the PR-2's left arm along the
// scripted pour demonstration, warm-started from the previous sample (what ExecuteTrajectory
// does) and from a cold start (all joints 0); one physics step of the pour scene with the PR-2
// and 100 balls settled in the cup; whole pour and reach episodes of the scripted
// demonstrations with the PR-2 and with floating hands. Scenes are SceneSpec's defaults (the
// values of scenes/pour.yaml and scenes/reach.yaml) with a fixed layout seed, so two runs time
// the same work.
//
// Counters: items_per_second = IK solves / physics steps per second; iterations = mean DLS
// iterations per solve; converged = fraction of solves that converged; realtime_factor =
// simulated seconds per wall second (episodes: from EpisodeResult, incl. the hold, wall time incl.
// settling the balls), realtime_factor_cpu the same per CPU second of this process (on a
// shared, loaded machine the wall clock also counts time spent waiting for a core); contacts =
// active contacts in the stepped state; spilled / reached = the episode's outcome (a check that the
// benchmark runs something meaningful); BM_PourEpisodeBalls repeats the PR-2 pour episode with
// 100, 200 and 400 balls (one iteration each) and reports data_mb, the size of one mjData;
// BM_RetimePourEpisode times what retimed execution adds to a PR-2 pour episode.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <memory>
#include <vector>

#include "sim/mujoco_model.h"
#include "sim/robot/arm_ik.h"
#include "sim/robot/execute.h"
#include "sim/robot/pose.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::sim {
namespace {

constexpr std::uint64_t kSeed = 20200712;

SceneSpec Spec(Task task) {
  SceneSpec spec;
  spec.task = task;
  return spec;
}

// One scene and its demonstration, built once per benchmark.
struct Setup {
  SceneSpec spec;
  SceneLayout layout;
  std::unique_ptr<Scene> scene;
  PoseTrajectory demo;

  Setup(Task task, Carrier carrier) : spec(Spec(task)), layout(SampleLayout(spec, kSeed)) {
    scene = std::make_unique<Scene>(spec, layout, carrier);
    demo = ScriptedDemonstration(spec, layout, kSeed);
  }
};

// IK along the pour demonstration. warm: each sample starts from the previous solution (the
// first from the solution of sample 0); cold: every sample starts from all joints 0.
void BM_IkAlongPourDemo(benchmark::State& state) {
  const bool warm = state.range(0) == 1;
  const Setup setup(Task::kPour, Carrier::kPr2);
  const mjModel& model = setup.scene->model();
  const ArmIk ik(model, Arm::kLeft);
  MjDataPtr scratch = setup.scene->MakeInitialState();
  const Eigen::Index samples = setup.demo.poses.rows();
  std::vector<Eigen::Isometry3d> targets;
  for (Eigen::Index i = 0; i < samples; ++i) {
    targets.push_back(PoseFromXyzRpy(setup.demo.poses.row(i).transpose()));
  }
  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd q_first = ik.Solve(targets[0], zeros, *scratch).q;
  long solves = 0;
  long iterations = 0;
  long converged = 0;
  for (auto _ : state) {
    Eigen::VectorXd q = q_first;
    for (Eigen::Index i = 0; i < samples; ++i) {
      const IkResult result = ik.Solve(targets[i], warm ? q : zeros, *scratch);
      q = result.q;
      iterations += result.iterations;
      converged += result.converged ? 1 : 0;
      ++solves;
    }
    benchmark::DoNotOptimize(q.data());
  }
  state.SetItemsProcessed(solves);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(solves);
  state.counters["converged"] = static_cast<double>(converged) / static_cast<double>(solves);
}
BENCHMARK(BM_IkAlongPourDemo)->ArgName("warm")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

// One Scene::Step (mj_step1/2 with both arm controllers holding) of the pour scene, PR-2 and
// 100 balls resting in the upright cup.
void BM_StepPourScene(benchmark::State& state) {
  const Setup setup(Task::kPour, Carrier::kPr2);
  MjDataPtr data = setup.scene->MakeInitialState();
  const auto wall_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    setup.scene->Step(data.get());
  }
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double sim_seconds =
      setup.scene->model().opt.timestep * static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  state.counters["realtime_factor"] = sim_seconds / wall_seconds;
  // Per CPU second (Google Benchmark's rates use CPU time): what an idle core would give.
  state.counters["realtime_factor_cpu"] =
      benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.counters["contacts"] = data->ncon;
  state.counters["balls"] = static_cast<double>(setup.scene->ball_bodies().size());
}
BENCHMARK(BM_StepPourScene)->Unit(benchmark::kMicrosecond);

// The retiming of one PR-2 pour episode (RetimeTrajectory: IK along the demonstration, the
// joint spline, the problem rows from inverse dynamics on the scene's model, two TOPP-RA
// passes), the part of an episode that retimed execution adds. The demonstration here runs at
// the plan's speed; a fast plan (time_scale 0.4: the same path in 2 s) makes the retiming
// work. Compare with BM_Episode/pour/floating:0 (the whole episode).
void BM_RetimePourEpisode(benchmark::State& state) {
  const Setup setup(Task::kPour, Carrier::kPr2);
  MjDataPtr data = setup.scene->MakeStartPose();
  PoseTrajectory plan = setup.demo;
  plan.duration_s *= static_cast<double>(state.range(0)) / 10.0;
  ExecutionOptions options;
  double duration = 0;
  for (auto _ : state) {
    const RetimedPath path = RetimeTrajectory(setup.scene->model(), *data, plan, options);
    duration = path.duration();
  }
  state.counters["grid_points"] =
      static_cast<double>((plan.poses.rows() - 1) * options.retiming.intervals_per_segment + 1);
  state.counters["duration_ratio"] = duration / plan.duration_s;
}
BENCHMARK(BM_RetimePourEpisode)->ArgName("time_scale_x10")->Arg(10)->Arg(4)->Unit(
    benchmark::kMillisecond);

// Runs the episode once per benchmark iteration; sets the timing counters (realtime factor per
// wall and per CPU second, settling time, completed) and returns the last result.
EpisodeResult TimeEpisodes(benchmark::State& state, const Scene& scene, const PoseTrajectory& demo) {
  double sim_seconds = 0;
  double wall_seconds = 0;
  double cpu_seconds = 0;
  EpisodeResult result;
  for (auto _ : state) {
    const std::clock_t cpu_start = std::clock();
    result = RunEpisode(scene, demo);
    cpu_seconds += static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    sim_seconds += result.sim_seconds;
    wall_seconds += result.wall_seconds;
  }
  state.counters["realtime_factor"] = wall_seconds > 0 ? sim_seconds / wall_seconds : 0.0;
  state.counters["realtime_factor_cpu"] = cpu_seconds > 0 ? sim_seconds / cpu_seconds : 0.0;
  state.counters["settle_s"] = result.settle_seconds;
  state.counters["completed"] = result.completed ? 1 : 0;
  return result;
}

// A whole episode of the scripted demonstration (tip early for the pour): initial state,
// trajectory, 1 s hold, metrics. Arg: 0 = PR-2, 1 = floating hands.
void BM_Episode(benchmark::State& state, Task task) {
  const Carrier carrier = state.range(0) == 0 ? Carrier::kPr2 : Carrier::kFloatingHands;
  const Setup setup(task, carrier);
  const EpisodeResult result = TimeEpisodes(state, *setup.scene, setup.demo);
  state.counters["max_tracking_error_mm"] = 1000 * result.max_tracking_error_m;
  if (task == Task::kPour) {
    state.counters["spilled"] = result.pour.balls_spilled;
    state.counters["in_container"] = result.pour.balls_in_container;
  } else {
    state.counters["reached"] = result.reach.reached_target ? 1 : 0;
    state.counters["bowl_clearance_mm"] = 1000 * result.reach.bowl_clearance_m;
  }
}
BENCHMARK_CAPTURE(BM_Episode, pour, Task::kPour)
    ->ArgName("floating")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
// The pour episode of BM_Episode (PR-2) with Arg balls in the cup: how time and the size of the
// episode's mjData (data_mb, MuJoCo's buffer) grow with the ball count.
void BM_PourEpisodeBalls(benchmark::State& state) {
  SceneSpec spec = Spec(Task::kPour);
  spec.pour.ball_count = static_cast<int>(state.range(0));
  const SceneLayout layout = SampleLayout(spec, kSeed);
  const Scene scene(spec, layout, Carrier::kPr2);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, kSeed);
  const EpisodeResult result = TimeEpisodes(state, scene, demo);
  state.counters["spilled"] = result.pour.balls_spilled;
  state.counters["in_container"] = result.pour.balls_in_container;
  state.counters["data_mb"] = static_cast<double>(MakeData(scene.model())->nbuffer) / 1e6;
}
BENCHMARK(BM_PourEpisodeBalls)
    ->ArgName("balls")
    ->Arg(100)
    ->Arg(200)
    ->Arg(400)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_Episode, reach, Task::kReach)
    ->ArgName("floating")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ltldmp::sim

BENCHMARK_MAIN();
