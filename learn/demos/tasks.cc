#include "learn/demos/tasks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "base/check.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "base/uniform.h"
#include "learn/demos/curves.h"

namespace ltldmp::learn::demos {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxPatrolAttempts = 1000;

std::string Num(double value) { return base::FormatSignificant(value, 6); }

std::string Point(const Eigen::Vector2d& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * base::UniformUnit(rng);
}

Eigen::Vector2d UniformIn(std::mt19937_64& rng, const Box2d& box) {
  const double x = Uniform(rng, box.lo.x(), box.hi.x());
  const double y = Uniform(rng, box.lo.y(), box.hi.y());
  return {x, y};
}

void ValidateBox(const Box2d& box, const char* field) {
  const auto bad = [&](const std::string& what) {
    throw base::InputError(std::string("GeneratorOptions.") + field + ": " + what);
  };
  if (!box.lo.allFinite() || !box.hi.allFinite()) {
    bad("lo and hi must be finite, got lo " + Point(box.lo) + ", hi " + Point(box.hi));
  }
  if (!(box.lo.array() <= box.hi.array()).all()) {
    bad("lo must be <= hi component-wise, got lo " + Point(box.lo) + ", hi " + Point(box.hi));
  }
}

double MinDistance(const Eigen::MatrixXd& points, const Eigen::Vector2d& target) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < points.rows(); ++t) {
    const double dx = points(t, 0) - target.x();
    const double dy = points(t, 1) - target.y();
    best = std::min(best, dx * dx + dy * dy);
  }
  return std::sqrt(best);
}

Eigen::MatrixXd DenseCurve(const Eigen::Vector2d& start, const Eigen::Vector2d& attractor,
                           const Eigen::Vector2d& goal, int dense_samples) {
  Eigen::MatrixXd knots(3, 2);
  knots.row(0) = start.transpose();
  knots.row(1) = attractor.transpose();
  knots.row(2) = goal.transpose();
  return NaturalCubicSpline(knots).Sample(dense_samples);
}

// Unit left normal of the trajectory at sample j (central difference inside, one-sided at the
// ends).
Eigen::Vector2d LeftNormal(const Eigen::MatrixXd& trajectory, int j) {
  const int last = static_cast<int>(trajectory.rows()) - 1;
  const int a = std::max(j - 1, 0);
  const int b = std::min(j + 1, last);
  Eigen::Vector2d tangent = (trajectory.row(b) - trajectory.row(a)).transpose();
  tangent.normalize();
  return {-tangent.y(), tangent.x()};
}

}  // namespace

std::string_view TaskName(Task task) {
  switch (task) {
    case Task::kAvoid:
      return "avoid";
    case Task::kPatrol:
      return "patrol";
    case Task::kSteady:
      return "steady";
    case Task::kSlow:
      return "slow";
  }
  LTLDMP_DEMAND(!"TaskName: invalid Task value");
}

Task ParseTask(std::string_view name) {
  for (Task task : kAllTasks) {
    if (TaskName(task) == name) return task;
  }
  std::string valid;
  for (Task task : kAllTasks) {
    if (!valid.empty()) valid += ", ";
    valid += TaskName(task);
  }
  throw base::InputError("unknown 2-D task '" + std::string(name) + "'; expected one of: " + valid);
}

std::string_view SpecVariantName(SpecVariant variant) {
  switch (variant) {
    case SpecVariant::kPaper:
      return "paper";
    case SpecVariant::kAuthors:
      return "authors";
  }
  LTLDMP_DEMAND(!"SpecVariantName: invalid SpecVariant value");
}

SpecVariant ParseSpecVariant(std::string_view name) {
  if (name == "paper") return SpecVariant::kPaper;
  if (name == "authors") return SpecVariant::kAuthors;
  throw base::InputError("unknown specification variant '" + std::string(name) +
                         "'; expected one of: paper, authors");
}

std::string_view SpecText(Task task, SpecVariant variant) {
  const bool paper = variant == SpecVariant::kPaper;
  switch (task) {
    case Task::kAvoid:
      return paper ? "G(norm(p - o2)^2 >= 0.1)" : "G(norm(p - o2) > 0.1)";
    case Task::kPatrol:
      return "F(p == o2) & F(p == o3)";
    case Task::kSteady:
      return "G(p[1] >= 0.25 & p[1] <= 0.75)";
    case Task::kSlow:
      return paper ? "G(norm(d(p)) <= 0.015)" : "G(norm(d(p)) < 0.01)";
  }
  LTLDMP_DEMAND(!"SpecText: invalid Task value");
}

void GeneratorOptions::Validate() const {
  ValidateBox(start_box, "start_box");
  ValidateBox(goal_box, "goal_box");
  ValidateBox(attractor_box, "attractor_box");
  ValidateBox(steady_start_box, "steady_start_box");
  ValidateBox(steady_goal_box, "steady_goal_box");
  ValidateBox(steady_attractor_box, "steady_attractor_box");
  ValidateBox(distractor_box, "distractor_box");
  const auto bad = [](const char* field, const std::string& what) {
    throw base::InputError(std::string("GeneratorOptions.") + field + ": " + what);
  };
  if (!(avoid_radius > 0.0 && std::isfinite(avoid_radius))) {
    bad("avoid_radius", "must be finite and > 0, got " + Num(avoid_radius));
  }
  for (double f : patrol_fractions) {
    if (!(f >= 0.0 && f <= 1.0)) {
      bad("patrol_fractions", "each must lie in [0, 1], got " + Num(f));
    }
  }
  if (!(patrol_offset_min > 0.0 && std::isfinite(patrol_offset_min))) {
    bad("patrol_offset_min", "must be finite and > 0, got " + Num(patrol_offset_min));
  }
  if (!(patrol_offset_max >= patrol_offset_min && std::isfinite(patrol_offset_max))) {
    bad("patrol_offset_max", "must be finite and >= patrol_offset_min (" + Num(patrol_offset_min) +
                                 "), got " + Num(patrol_offset_max));
  }
  if (!(wobble_amplitude >= 0.0 && std::isfinite(wobble_amplitude))) {
    bad("wobble_amplitude", "must be finite and >= 0, got " + Num(wobble_amplitude));
  }
  if (wobble_periods < 0) {
    bad("wobble_periods", "must be >= 0, got " + std::to_string(wobble_periods));
  }
  if (!(slow_contrast >= 0.0 && slow_contrast < 1.0)) {
    bad("slow_contrast", "must lie in [0, 1), got " + Num(slow_contrast));
  }
  if (dense_samples < 2) {
    bad("dense_samples", "must be >= 2, got " + std::to_string(dense_samples));
  }
}

Demonstration GenerateDemonstration(Task task, int samples, std::mt19937_64& rng,
                                    const GeneratorOptions& options) {
  if (samples < 2) {
    throw base::InputError("GenerateDemonstration: samples must be >= 2, got " +
                           std::to_string(samples));
  }
  options.Validate();
  const bool steady = task == Task::kSteady;

  // Patrol redraws the whole scene when the curve comes too close to a patrol point
  // elsewhere; the other tasks take the first draw.
  for (int attempt = 0; attempt < kMaxPatrolAttempts; ++attempt) {
    Demonstration demo;
    Scene2d& scene = demo.scene;
    scene.start = UniformIn(rng, steady ? options.steady_start_box : options.start_box);
    scene.goal = UniformIn(rng, steady ? options.steady_goal_box : options.goal_box);
    scene.objects[0] =
        UniformIn(rng, steady ? options.steady_attractor_box : options.attractor_box);
    const Eigen::MatrixXd dense =
        DenseCurve(scene.start, scene.objects[0], scene.goal, options.dense_samples);

    switch (task) {
      case Task::kAvoid: {
        // Uniform in the disc: radius R sqrt(U), angle 2 pi U.
        const double radius = options.avoid_radius * std::sqrt(base::UniformUnit(rng));
        const double angle = 2.0 * kPi * base::UniformUnit(rng);
        scene.objects[1] =
            scene.objects[0] + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        scene.objects[2] = UniformIn(rng, options.distractor_box);
        demo.trajectory = ResampleByArcLength(dense, samples);
        return demo;
      }
      case Task::kPatrol: {
        demo.trajectory = ResampleByArcLength(dense, samples);
        bool placed = true;
        for (int k = 0; k < 2; ++k) {
          const int j = static_cast<int>(std::lround(options.patrol_fractions[k] * (samples - 1)));
          const double offset = Uniform(rng, options.patrol_offset_min, options.patrol_offset_max);
          const double side = k == 0 ? 1.0 : -1.0;  // o2 left of the curve, o3 right
          const Eigen::Vector2d anchor = demo.trajectory.row(j).transpose();
          const Eigen::Vector2d point = anchor + side * offset * LeftNormal(demo.trajectory, j);
          scene.objects[1 + k] = point;
          placed = placed && MinDistance(demo.trajectory, point) >= options.patrol_offset_min &&
                   MinDistance(dense, point) >= options.patrol_offset_min;
        }
        if (!placed) continue;
        return demo;
      }
      case Task::kSteady: {
        scene.objects[1] = UniformIn(rng, options.distractor_box);
        scene.objects[2] = UniformIn(rng, options.distractor_box);
        const Eigen::VectorXd length = CumulativeLength(dense);
        Eigen::MatrixXd wobbled = dense;
        const double total = length(length.size() - 1);
        for (Eigen::Index t = 0; t < wobbled.rows(); ++t) {
          const double u = length(t) / total;
          wobbled(t, 1) +=
              options.wobble_amplitude * std::sin(2.0 * kPi * options.wobble_periods * u);
        }
        // sin(2 pi n) is not exactly 0 in floating point: keep start and goal exact.
        wobbled.row(0) = dense.row(0);
        wobbled.row(wobbled.rows() - 1) = dense.row(dense.rows() - 1);
        demo.trajectory = ResampleByArcLength(wobbled, samples);
        return demo;
      }
      case Task::kSlow: {
        scene.objects[1] = UniformIn(rng, options.distractor_box);
        scene.objects[2] = UniformIn(rng, options.distractor_box);
        demo.trajectory = ResampleFastMiddle(dense, samples, options.slow_contrast);
        return demo;
      }
    }
    LTLDMP_DEMAND(!"GenerateDemonstration: invalid Task value");
  }
  throw std::runtime_error(
      "GenerateDemonstration: could not place the patrol points " + Num(options.patrol_offset_min) +
      " to " + Num(options.patrol_offset_max) + " off the curve in " +
      std::to_string(kMaxPatrolAttempts) +
      " draws; the curve keeps coming closer than patrol_offset_min elsewhere");
}

std::vector<Demonstration> GenerateDemonstrations(Task task, int count, int samples,
                                                  std::mt19937_64& rng,
                                                  const GeneratorOptions& options) {
  if (count < 0) {
    throw base::InputError("GenerateDemonstrations: count must be >= 0, got " +
                           std::to_string(count));
  }
  std::vector<Demonstration> demos;
  demos.reserve(count);
  for (int i = 0; i < count; ++i)
    demos.push_back(GenerateDemonstration(task, samples, rng, options));
  return demos;
}

}  // namespace ltldmp::learn::demos
