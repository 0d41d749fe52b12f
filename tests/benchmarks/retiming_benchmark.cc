// Speed of path retiming (sim/robot/path_retiming.h) on the size a plan has: 100 grid points,
// 7 joints, velocity and acceleration rows, optionally 7 torque-like rows (a, b, c drawn at
// random, as inverse dynamics would give). Measures only; nothing is asserted.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>

#include "base/uniform.h"
#include "sim/robot/path_retiming.h"

namespace {

using ltldmp::sim::JointPath;
using ltldmp::sim::RetimingProblem;

RetimingProblem SevenJointProblem(bool torque_rows) {
  constexpr int kPoints = 100, kJoints = 7;
  std::mt19937_64 rng(1);
  auto draw = [&](double lo, double hi) { return lo + (hi - lo) * ltldmp::base::UniformUnit(rng); };
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(kPoints, 0.0, 3.0);
  JointPath path{Eigen::MatrixXd(kPoints, kJoints), Eigen::MatrixXd(kPoints, kJoints),
                 Eigen::MatrixXd(kPoints, kJoints)};
  for (int j = 0; j < kJoints; ++j) {
    const double amp = draw(0.2, 1.0), w = draw(0.5, 3.0), phase = draw(0.0, 6.3);
    for (int i = 0; i < kPoints; ++i) {
      path.q(i, j) = amp * std::sin(w * grid(i) + phase);
      path.dq(i, j) = amp * w * std::cos(w * grid(i) + phase);
      path.ddq(i, j) = -amp * w * w * std::sin(w * grid(i) + phase);
    }
  }
  RetimingProblem p =
      ltldmp::sim::JointLimitProblem(grid, path, Eigen::VectorXd::Constant(kJoints, 1.0),
                                     Eigen::VectorXd::Constant(kJoints, 4.0), 4.0);
  if (torque_rows) {
    const Eigen::Index rows = p.a.cols();
    for (Eigen::MatrixXd* m : {&p.a, &p.b, &p.c, &p.lower, &p.upper}) {
      m->conservativeResize(kPoints, rows + kJoints);
    }
    for (int i = 0; i < kPoints; ++i) {
      for (int j = 0; j < kJoints; ++j) {
        p.a(i, rows + j) = draw(-2.0, 2.0);
        p.b(i, rows + j) = draw(-1.0, 1.0);
        p.c(i, rows + j) = draw(-3.0, 3.0);
        p.lower(i, rows + j) = -10.0;
        p.upper(i, rows + j) = 10.0;
      }
    }
  }
  return p;
}

void BM_RetimeSevenJoints(benchmark::State& state) {
  const RetimingProblem problem = SevenJointProblem(state.range(0) != 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ltldmp::sim::RetimePath(problem));
  }
}
// 0: 14 rows (velocity, acceleration); 1: 21 rows (plus torque-like rows).
BENCHMARK(BM_RetimeSevenJoints)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SampleAtPhysicsSteps(benchmark::State& state) {
  const ltldmp::sim::RetimedPath path = ltldmp::sim::RetimePath(SevenJointProblem(false));
  for (auto _ : state) {
    double sum = 0.0;
    for (double t = 0.0; t < path.duration(); t += 0.002) {
      sum += ltldmp::sim::SamplePathTime(path, t).s;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_SampleAtPhysicsSteps)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
