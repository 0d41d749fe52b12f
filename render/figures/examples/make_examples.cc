// Renders every figure of render/figures/figures.h with made-up data into a folder (default: this
// source folder, through LTLDMP_FIGURES_EXAMPLES_DIR), as the examples in the README. Not a test:
// the data only look plausible; they come from no experiment.
//
// Usage: ltldmp_figures_examples [output_dir] [extension]   (extension: png (default), svg, pdf)

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <string>

#include "render/figures/figures.h"

namespace fig = ltldmp::figures;

namespace {

constexpr int kT = 100;

// A demonstration-like curve from (0.1, 0.15) to (0.9, 0.85): a bend to the right, then up.
Eigen::MatrixXd Demonstration() {
  Eigen::MatrixXd p(kT, 2);
  for (int t = 0; t < kT; ++t) {
    const double s = t / (kT - 1.0);
    p(t, 0) = 0.1 + 0.8 * (1 - std::pow(1 - s, 2.2));
    p(t, 1) = 0.15 + 0.7 * std::pow(s, 1.8) + 0.06 * std::sin(3 * M_PI * s);
  }
  return p;
}

// A curve from (0.1, 0.35) to (0.9, 0.6) whose hump leaves the band 0.25 <= y <= 0.75.
Eigen::MatrixXd HumpDemonstration() {
  Eigen::MatrixXd p(kT, 2);
  for (int t = 0; t < kT; ++t) {
    const double s = t / (kT - 1.0);
    p(t, 0) = 0.1 + 0.8 * s;
    p(t, 1) = 0.35 + 0.25 * s + 0.32 * std::pow(std::sin(M_PI * s), 2);
  }
  return p;
}

// The curve pushed by a bump of `amount` along direction `dir` around progress s0.
Eigen::MatrixXd Bump(const Eigen::MatrixXd& p, double s0, double width, Eigen::Vector2d dir,
                     double amount) {
  Eigen::MatrixXd q = p;
  for (int t = 0; t < kT; ++t) {
    const double s = t / (kT - 1.0);
    const double w = std::exp(-0.5 * std::pow((s - s0) / width, 2));
    q.row(t) += amount * w * dir.transpose();
  }
  return q;
}

// A small smooth deviation, as an unconstrained network would leave.
Eigen::MatrixXd Wobble(const Eigen::MatrixXd& p, double amount, double phase) {
  Eigen::MatrixXd q = p;
  for (int t = 0; t < kT; ++t) {
    const double s = t / (kT - 1.0);
    const double w = std::sin(M_PI * s);
    q(t, 0) += amount * w * std::sin(2 * M_PI * s + phase);
    q(t, 1) += amount * w * std::cos(3 * M_PI * s + phase);
  }
  return q;
}

Eigen::MatrixXd Smooth(const Eigen::MatrixXd& p, int radius, int passes) {
  Eigen::MatrixXd q = p;
  for (int k = 0; k < passes; ++k) {
    Eigen::MatrixXd r = q;
    for (int t = 1; t < kT - 1; ++t) {
      const int a = std::max(0, t - radius), b = std::min(kT - 1, t + radius);
      r.row(t) = q.middleRows(a, b - a + 1).colwise().mean();
    }
    q = r;
  }
  return q;
}

Eigen::MatrixXd ClampY(const Eigen::MatrixXd& p, double lo, double hi) {
  Eigen::MatrixXd q = p;
  for (int t = 0; t < kT; ++t) q(t, 1) = std::min(hi - 0.01, std::max(lo + 0.01, q(t, 1)));
  return Smooth(q, 3, 3);
}

// Fig. 3: the four one-shot tasks.
void WriteOneShot(const Eigen::MatrixXd& demo, const std::string& path) {
  fig::OneShotFigureData one_shot;
  fig::TrajectoryPanel avoid;
  avoid.title = "avoid";
  avoid.demonstration = demo;
  avoid.keep_out = {{Eigen::Vector2d(0.62, 0.33), 0.12}};
  avoid.unconstrained = Wobble(demo, 0.015, 0.3);
  avoid.learned = Bump(demo, 0.55, 0.12, Eigen::Vector2d(0.45, -0.9).normalized(), 0.16);
  fig::TrajectoryPanel patrol;
  patrol.title = "patrol";
  patrol.demonstration = demo;
  patrol.visit = {Eigen::Vector2d(0.35, 0.45), Eigen::Vector2d(0.75, 0.3)};
  patrol.unconstrained = Wobble(demo, 0.015, 1.0);
  patrol.learned = Bump(Bump(demo, 0.25, 0.09, Eigen::Vector2d(-0.4, 1).normalized(), 0.2), 0.62,
                        0.08, Eigen::Vector2d(0.3, -1).normalized(), 0.17);
  fig::TrajectoryPanel steady;
  steady.title = "steady";
  const Eigen::MatrixXd hump = HumpDemonstration();
  steady.demonstration = hump;
  steady.y_bounds = fig::Bounds{0.25, 0.75};
  steady.unconstrained = Wobble(hump, 0.015, 2.0);
  steady.learned = ClampY(hump, 0.25, 0.75);
  fig::TrajectoryPanel slow;
  slow.title = "slow";
  slow.demonstration = demo;
  slow.note = "G(norm(d(p)) <= 0.015)";
  slow.unconstrained = Wobble(demo, 0.015, 2.5);
  slow.learned = Smooth(demo, 8, 6);
  one_shot.panels = {avoid, patrol, steady, slow};
  fig::OneShotFigure(one_shot, path);
}

// Fig. 5: the three constraints at once.
void WriteElaboration(const std::string& path) {
  fig::ElaborationFigureData elaboration;
  fig::TrajectoryPanel& p = elaboration.panel;
  p.title = "avoid + steady + patrol";
  const Eigen::MatrixXd hump = HumpDemonstration();
  p.demonstration = hump;
  p.keep_out = {{Eigen::Vector2d(0.32, 0.56), 0.08}};
  p.visit = {Eigen::Vector2d(0.75, 0.4)};
  p.y_bounds = fig::Bounds{0.25, 0.75};
  p.unconstrained = Wobble(hump, 0.015, 0.7);
  p.learned = ClampY(Bump(Bump(hump, 0.28, 0.07, Eigen::Vector2d(0.6, -1).normalized(), 0.15), 0.8,
                          0.07, Eigen::Vector2d(0, -1), 0.3),
                     0.25, 0.75);
  fig::ElaborationFigure(elaboration, path);
}

// Fig. 6: losses that fall over two decades, the adversarial curve faster early on.
void WriteLossCurves(const std::string& path) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.25);
  fig::LossCurveFigureData loss;
  loss.title = "Test constraint loss: avoid";
  const int seeds = 5, epochs = 200;
  for (int c = 0; c < 2; ++c) {
    fig::LossCurve curve;
    curve.label = c == 0 ? "train-only" : "adversarial";
    curve.color = c == 0 ? fig::colors::kDemo : fig::colors::kLearned;
    curve.losses.resize(seeds, epochs);
    for (int s = 0; s < seeds; ++s) {
      for (int e = 0; e < epochs; ++e) {
        const double rate = c == 0 ? 25.0 : 12.0;
        const double floor = c == 0 ? 4e-4 : 3e-4;
        curve.losses(s, e) = (0.07 * std::exp(-e / rate) + floor) * std::exp(noise(rng));
      }
    }
    loss.curves.push_back(curve);
  }
  fig::LossCurveFigure(loss, path);
}

// A pour's six pose dimensions over normalised time, n samples; tip_delay shifts the tipping.
fig::PoseSeries PourPose(int n, double tip_delay, double wobble) {
  fig::PoseSeries s;
  s.time.resize(n);
  s.pose.resize(n, 6);
  for (int i = 0; i < n; ++i) {
    const double t = i / (n - 1.0);
    s.time[i] = t;
    s.pose(i, 0) = 0.45 + 0.25 * std::tanh(6 * (t - 0.3 + tip_delay * 0.5));
    s.pose(i, 1) = 0.1 - 0.2 * t + 0.05 * std::sin(4 * t) + 0.5 * tip_delay * std::sin(M_PI * t);
    s.pose(i, 2) = 0.8 + 0.05 * std::sin(M_PI * t);
    s.pose(i, 3) = -0.1 + 0.9 / (1 + std::exp(-18 * (t - 0.5 - tip_delay))) +
                   wobble * std::exp(-std::pow((t - 0.1) / 0.04, 2));
    s.pose(i, 4) = 0.05 * std::cos(3 * t);
    s.pose(i, 5) = 0.2 - 0.1 * t + wobble * 0.1 * std::sin(6 * t);
  }
  return s;
}

// Fig. 8: six pose dimensions of a pour over normalised time.
void WritePoseDimensions(const std::string& path) {
  fig::PoseDimensionsFigureData pose;
  const int n_demo = 60, n_learned = 100;
  pose.demonstration = PourPose(n_demo, 0.0, 0.25);
  pose.learned = PourPose(n_learned, 0.06, 0.0);
  fig::PoseDimensionsFigure(pose, path);
}

// Spill chart: 10 balls, 5 seeds per mode.
void WriteSpillChart(const std::string& path) {
  fig::SpillChartData spill;
  spill.modes = {
      {"unconstrained", {4, 5, 3, 6, 4}, {5, 4, 6, 3, 5}, {1, 1, 1, 1, 1}},
      {"constrained", {1, 0, 2, 1, 1}, {9, 10, 7, 9, 8}, {0, 0, 1, 0, 1}},
      {"refined", {0, 0, 1, 0, 0}, {10, 10, 9, 10, 9}, {0, 0, 0, 0, 1}},
  };
  fig::SpillChart(spill, path);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string dir = argc > 1 ? argv[1] : LTLDMP_FIGURES_EXAMPLES_DIR;
    const std::string ext = argc > 2 ? argv[2] : "png";
    WriteOneShot(Demonstration(), dir + "/fig3_one_shot." + ext);
    WriteElaboration(dir + "/fig5_elaboration." + ext);
    WriteLossCurves(dir + "/fig6_loss_curves." + ext);
    WritePoseDimensions(dir + "/fig8_pose_dimensions." + ext);
    WriteSpillChart(dir + "/spill_chart." + ext);
    std::printf("wrote the figures to %s\n", dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
