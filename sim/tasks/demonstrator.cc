#include "sim/tasks/demonstrator.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::sim {
namespace {

struct Waypoint {
  double t;  // fraction of the duration, [0, 1]
  XyzRpy pose;
};

std::string Str(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Standard normal from two generator outputs (Box-Muller), the same on every platform.
double Gaussian(std::mt19937_64& gen) {
  const double u1 = UniformFromBits(gen(), 1e-300, 1.0);
  const double u2 = UniformFromBits(gen(), 0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::vector<Waypoint> PourWaypoints(const SceneSpec& spec, const SceneLayout& layout,
                                    const DemonstratorOptions& options) {
  const PourSpec& p = spec.pour;
  const XyzRpy start = layout.left_start;
  // Over the container: the cup bottom `pour_clearance_m` above the rim, its axis above the
  // container's centre.
  const Eigen::Vector3d cup_offset = RotationFromRpy(start[3], start[4], start[5]) * p.cup_in_tool;
  XyzRpy over = start;
  over.head<3>() = layout.container - cup_offset;
  over.z() =
      layout.container.z() + p.container_inner_size.z() + options.pour_clearance_m - cup_offset.z();
  XyzRpy poured = over;
  poured[3] = start[3] + p.pour_roll_rad;
  auto between = [&](double f, double roll) {
    XyzRpy pose = start + f * (over - start);
    pose[3] = start[3] + roll;
    return pose;
  };
  if (options.pour_style == PourStyle::kCareful) {
    XyzRpy lifted = between(0.5, 0);
    lifted.z() = over.z();
    return {{0.0, start}, {0.3, lifted}, {0.55, over}, {0.85, poured}, {1.0, poured}};
  }
  // Tipping early: the cup reaches 90 degrees about halfway to the container and keeps
  // tipping while it travels on, so it pours partly onto the floor, partly into the container.
  XyzRpy tipping = between(0.5, 0.5 * M_PI);
  tipping.z() = start.z() + 0.8 * (over.z() - start.z());
  return {{0.0, start}, {0.4, tipping}, {0.62, poured}, {1.0, poured}};
}

std::vector<Waypoint> ReachWaypoints(const SceneLayout& layout) {
  const XyzRpy start = layout.left_start;
  XyzRpy end = start;
  end.head<3>() = layout.red_cube;
  return {{0.0, start}, {0.85, end}, {1.0, end}};
}

}  // namespace

void DemonstratorOptions::Validate() const {
  auto bad = [](const std::string& field, const std::string& expected, double got) {
    throw base::InputError("DemonstratorOptions." + field + ": expected " + expected + ", got " +
                           Str(got));
  };
  if (!(tremor_position_m >= 0 && std::isfinite(tremor_position_m)))
    bad("tremor_position_m", ">= 0", tremor_position_m);
  if (!(tremor_angle_rad >= 0 && std::isfinite(tremor_angle_rad)))
    bad("tremor_angle_rad", ">= 0", tremor_angle_rad);
  if (!(tremor_cutoff_hz > 0 && tremor_cutoff_hz < 10))
    bad("tremor_cutoff_hz", "a value in (0, 10)", tremor_cutoff_hz);
  if (!(timing_jitter >= 0 && timing_jitter <= 0.4))
    bad("timing_jitter", "a value in [0, 0.4]", timing_jitter);
  if (!(pour_clearance_m > 0 && std::isfinite(pour_clearance_m)))
    bad("pour_clearance_m", "> 0", pour_clearance_m);
}

double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

PoseTrajectory ScriptedDemonstration(const SceneSpec& spec, const SceneLayout& layout,
                                     std::uint64_t seed, const DemonstratorOptions& options) {
  spec.Validate();
  options.Validate();
  std::mt19937_64 gen(seed);
  std::vector<Waypoint> waypoints =
      spec.task == Task::kPour ? PourWaypoints(spec, layout, options) : ReachWaypoints(layout);
  // Timing noise: inner waypoints move within a fraction of their neighbouring segments, so
  // the order is kept.
  const std::vector<Waypoint> nominal = waypoints;
  for (size_t k = 1; k + 1 < waypoints.size(); ++k) {
    const double left = nominal[k].t - nominal[k - 1].t;
    const double right = nominal[k + 1].t - nominal[k].t;
    const double u = UniformFromBits(gen(), -1.0, 1.0);
    waypoints[k].t += options.timing_jitter * (u < 0 ? u * left : u * right);
  }

  const int samples = spec.episode_samples;
  const double duration = spec.episode_duration_s;
  const double dt = duration / (samples - 1);
  PoseTrajectory trajectory;
  trajectory.duration_s = duration;
  trajectory.poses.resize(samples, 6);
  for (int i = 0; i < samples; ++i) {
    const double f = static_cast<double>(i) / (samples - 1);
    size_t k = 0;
    while (k + 2 < waypoints.size() && f > waypoints[k + 1].t) ++k;
    const Waypoint& a = waypoints[k];
    const Waypoint& b = waypoints[k + 1];
    const double s = MinimumJerk((f - a.t) / (b.t - a.t));
    trajectory.poses.row(i) = (a.pose + s * (b.pose - a.pose)).transpose();
  }

  // Tremor: white noise through two first-order low-pass stages (smooth, no jumps between
  // samples), scaled to the requested RMS, faded in over the first 0.3 s so the demo starts
  // exactly at the start pose.
  const double alpha = 1.0 - std::exp(-2.0 * M_PI * options.tremor_cutoff_hz * dt);
  Eigen::MatrixXd tremor(samples, 6);
  for (int j = 0; j < 6; ++j) {
    double y1 = 0, y2 = 0;
    for (int i = -20; i < samples; ++i) {  // 20 warm-up samples
      y1 += alpha * (Gaussian(gen) - y1);
      y2 += alpha * (y1 - y2);
      if (i >= 0) tremor(i, j) = y2;
    }
    const double rms = std::sqrt(tremor.col(j).squaredNorm() / samples);
    const double amplitude = j < 3 ? options.tremor_position_m : options.tremor_angle_rad;
    if (rms > 0) tremor.col(j) *= amplitude / rms;
  }
  for (int i = 0; i < samples; ++i) {
    const double fade = std::min(1.0, (i * dt) / 0.3);
    trajectory.poses.row(i) += fade * tremor.row(i);
  }
  return trajectory;
}

}  // namespace ltldmp::sim
