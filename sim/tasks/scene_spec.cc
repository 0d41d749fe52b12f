#include "sim/tasks/scene_spec.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "base/uniform.h"
#include "sim/robot/pose.h"

namespace ltldmp::sim {
namespace {

// PR-2 fixed offsets (models/pr2/pr2.urdf): base_footprint -> base_link -> torso_lift_link.
constexpr double kBaseLinkHeight = 0.051;
constexpr double kTorsoLiftMax = 0.33;

std::string Str(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

[[noreturn]] void Bad(const std::string& field, const std::string& expected,
                      const std::string& got) {
  throw InvalidSceneSpec(field, expected, got);
}

void Positive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0)) Bad(field, "a finite value > 0", Str(v));
}

void Finite(const std::string& field, const Eigen::VectorXd& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      Bad(field, "finite numbers", Str(v[i]) + " at index " + std::to_string(i));
  }
}

void ValidRange(const std::string& field, const Box3& box) {
  Finite(field + ".lo", box.lo);
  Finite(field + ".hi", box.hi);
  for (int i = 0; i < 3; ++i) {
    if (box.lo[i] > box.hi[i]) {
      Bad(field, "lo <= hi in every coordinate",
          "lo " + Str(box.lo[i]) + " > hi " + Str(box.hi[i]) + " at index " + std::to_string(i));
    }
  }
}

Eigen::Vector3d Draw(std::mt19937_64& gen, const Box3& box) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = UniformFromBits(gen(), box.lo[i], box.hi[i]);
  return v;
}

}  // namespace

std::string TaskName(Task task) { return std::string(base::NameOf(kTaskNames, task)); }

void SceneSpec::Validate() const {
  if (!(torso_lift_m >= 0 && torso_lift_m <= kTorsoLiftMax)) {
    Bad("torso_lift_m", "a value in [0, 0.33]", Str(torso_lift_m));
  }
  Positive("episode_duration_s", episode_duration_s);
  if (episode_samples < 2) Bad("episode_samples", ">= 2", std::to_string(episode_samples));
  Positive("timestep_s", timestep_s);
  if (timestep_s > 0.01) Bad("timestep_s", "<= 0.01 (balls tunnel through walls)", Str(timestep_s));

  const PourSpec& p = pour;
  if (p.ball_count < 1) Bad("pour.ball_count", ">= 1", std::to_string(p.ball_count));
  Positive("pour.ball_radius_m", p.ball_radius_m);
  Positive("pour.ball_density_kg_m3", p.ball_density_kg_m3);
  Positive("pour.cup_inner_radius_m", p.cup_inner_radius_m);
  Positive("pour.cup_height_m", p.cup_height_m);
  if (p.cup_wall_count < 6) Bad("pour.cup_wall_count", ">= 6", std::to_string(p.cup_wall_count));
  Positive("pour.cup_wall_thickness_m", p.cup_wall_thickness_m);
  Positive("pour.cup_bottom_thickness_m", p.cup_bottom_thickness_m);
  if (2 * p.ball_radius_m >= p.cup_inner_radius_m) {
    Bad("pour.ball_radius_m", "< cup_inner_radius_m / 2 (" + Str(p.cup_inner_radius_m / 2) + ")",
        Str(p.ball_radius_m));
  }
  Finite("pour.cup_in_tool", p.cup_in_tool);
  for (int i = 0; i < 3; ++i) {
    Positive("pour.container_inner_size[" + std::to_string(i) + "]", p.container_inner_size[i]);
  }
  Positive("pour.container_wall_thickness_m", p.container_wall_thickness_m);
  Finite("pour.container_in_tool", p.container_in_tool);
  Finite("pour.left_start_base", p.left_start_base);
  Finite("pour.right_hold_base", p.right_hold_base);
  if (!std::isfinite(p.pour_roll_rad))
    Bad("pour.pour_roll_rad", "a finite angle", Str(p.pour_roll_rad));
  ValidRange("pour.left_start_jitter", p.left_start_jitter);
  ValidRange("pour.container_jitter", p.container_jitter);
  if (!(std::isfinite(p.settle_s) && p.settle_s >= 0))
    Bad("pour.settle_s", ">= 0", Str(p.settle_s));

  const ReachSpec& r = reach;
  Finite("reach.table_center_xy", r.table_center_xy);
  Positive("reach.table_size_xy[0]", r.table_size_xy[0]);
  Positive("reach.table_size_xy[1]", r.table_size_xy[1]);
  Positive("reach.table_height_m", r.table_height_m);
  Finite("reach.start_base", r.start_base);
  ValidRange("reach.start_jitter", r.start_jitter);
  Positive("reach.red_cube_size_m", r.red_cube_size_m);
  ValidRange("reach.red_cube_range", r.red_cube_range);
  Positive("reach.bowl_radius_m", r.bowl_radius_m);
  Positive("reach.bowl_height_m", r.bowl_height_m);
  ValidRange("reach.bowl_range", r.bowl_range);
  Positive("reach.green_cube_size_m", r.green_cube_size_m);
  ValidRange("reach.green_cube_range", r.green_cube_range);
  Positive("reach.reach_tolerance_m", r.reach_tolerance_m);
}

Eigen::Vector3d WorldFromTorso(double torso_lift_m) {
  return Eigen::Vector3d(0, 0, kBaseLinkHeight) + TorsoInBaseLink(torso_lift_m).translation();
}

Eigen::Vector3d TorsoFromBase(const Eigen::Vector3d& position_base, double torso_lift_m) {
  return TorsoInBaseLink(torso_lift_m).inverse() * position_base;
}

double UniformFromBits(std::uint64_t bits, double lo, double hi) {
  // The top 53 bits give a double in [0, 1) exactly; lo + u * (hi - lo) stays in [lo, hi].
  const double u = base::UnitFromBits(bits);
  const double v = lo + u * (hi - lo);
  return v > hi ? hi : v;
}

SceneLayout SampleLayout(const SceneSpec& spec, std::uint64_t seed) {
  spec.Validate();
  std::mt19937_64 gen(seed);
  SceneLayout layout;
  layout.seed = seed;
  const double lift = spec.torso_lift_m;
  layout.world_from_torso = WorldFromTorso(lift);
  // Draw every range for both tasks in a fixed order, so one task's layout does not depend on
  // whether the other's ranges changed.
  const Eigen::Vector3d left_jitter = Draw(gen, spec.pour.left_start_jitter);
  const Eigen::Vector3d container_jitter = Draw(gen, spec.pour.container_jitter);
  const Eigen::Vector3d reach_jitter = Draw(gen, spec.reach.start_jitter);
  const Eigen::Vector3d red = Draw(gen, spec.reach.red_cube_range);
  const Eigen::Vector3d bowl = Draw(gen, spec.reach.bowl_range);
  const Eigen::Vector3d green = Draw(gen, spec.reach.green_cube_range);

  if (spec.task == Task::kPour) {
    const PourSpec& p = spec.pour;
    XyzRpy left = p.left_start_base;
    left.head<3>() += left_jitter;
    layout.left_start = BaseLinkToTorso(left, lift);
    XyzRpy right = p.right_hold_base;
    right.head<3>() += container_jitter;
    layout.right_hold = BaseLinkToTorso(right, lift);
    const Eigen::Matrix3d r_right = RotationFromRpy(right[3], right[4], right[5]);
    layout.container = layout.right_hold.head<3>() + r_right * p.container_in_tool;
  } else {
    const ReachSpec& r = spec.reach;
    XyzRpy start = r.start_base;
    start.head<3>() += reach_jitter;
    layout.left_start = BaseLinkToTorso(start, lift);
    const double top = r.table_height_m;
    layout.red_cube =
        TorsoFromBase(Eigen::Vector3d(red.x(), red.y(), top + r.red_cube_size_m / 2), lift);
    layout.bowl =
        TorsoFromBase(Eigen::Vector3d(bowl.x(), bowl.y(), top + r.bowl_height_m / 2), lift);
    layout.green_cube =
        TorsoFromBase(Eigen::Vector3d(green.x(), green.y(), top + r.green_cube_size_m / 2), lift);
  }
  return layout;
}

}  // namespace ltldmp::sim
