#pragma once
// The pour and reach scenes as plain data: object sizes, the held poses and the ranges a seed
// places things in (what scenes/<task>.yaml holds; experiments/robot/scene_config reads it), and
// SampleLayout, which draws one concrete placement from a seed. No MuJoCo here: Scene
// (scene.h) turns a spec and a layout into a model.
//
// Frames: `world` has its origin at the PR-2's base_footprint, z up. The PR-2 base_link is
// 0.051 m above it and the torso frame (torso_lift_link) is base_link + (-0.05, 0, 0.739675 +
// torso_lift_m), without rotation (models/pr2/pr2.urdf). Trajectories and layouts are 6-D tool
// poses in the torso frame: x, y, z in metres, then roll, pitch, yaw in radians with
// R = Rz(yaw) * Ry(pitch) * Rx(roll) (URDF convention). Ranges in the YAML are in base_link,
// like the poses of the real set-up (scenes/README.md). Poses are sim/robot/pose.h's XyzRpy.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "base/name_table.h"
#include "sim/robot/pose.h"

namespace ltldmp::sim {

enum class Task { kPour, kReach };

/// What holds the tools: the PR-2, or floating hands (no robot; scene.h).
enum class Carrier { kPr2, kFloatingHands };
/// The names of Carrier in files, on the command line and in Python.
inline constexpr base::Named<Carrier> kCarrierNames[] = {{"pr2", Carrier::kPr2},
                                                         {"floating_hands", Carrier::kFloatingHands}};

/// "pour" / "reach".
inline constexpr base::Named<Task> kTaskNames[] = {{"pour", Task::kPour}, {"reach", Task::kReach}};
std::string TaskName(Task task);

/// A closed interval [lo, hi] per coordinate; lo == hi fixes the coordinate.
struct Box3 {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

struct PourSpec {
  int ball_count = 100;
  double ball_radius_m = 0.0075;
  double ball_density_kg_m3 = 1000;
  // The cup: a box bottom and a ring of `cup_wall_count` thin box walls around its axis (the
  // tool's z axis when held upright). Its frame is at the centre of the bottom's top face.
  double cup_inner_radius_m = 0.045;
  double cup_height_m = 0.11;
  int cup_wall_count = 16;
  double cup_wall_thickness_m = 0.005;
  double cup_bottom_thickness_m = 0.006;
  // Cup frame in the left tool frame (position, m): the fingers clamp the cup's wall, so the
  // cup's axis is one radius ahead of the tool point along the tool's x axis, and the tool's x
  // axis (the roll axis) crosses the cup near mid-height.
  Eigen::Vector3d cup_in_tool = Eigen::Vector3d(0.05, 0, -0.05);
  // The container: an open box held in the right gripper; inner size x, y, height (m).
  Eigen::Vector3d container_inner_size = Eigen::Vector3d(0.22, 0.22, 0.1);
  double container_wall_thickness_m = 0.006;
  // Container frame (centre of the bottom's top face) in the right tool frame (m): held by
  // its wall facing the robot's right, 3 cm below the rim.
  Eigen::Vector3d container_in_tool = Eigen::Vector3d(0.113, 0, -0.07);
  // Held poses in base_link (m, rad), the real set-up's; the pour tips the cup to
  // `pour_roll_rad` about the tool's x axis.
  XyzRpy left_start_base = (XyzRpy() << 0.532, 0.4, 0.777, 0, 0, -M_PI / 2).finished();
  XyzRpy right_hold_base = (XyzRpy() << 0.524, -0.4, 0.884, 0, 0, M_PI / 2).finished();
  double pour_roll_rad = 0.75 * M_PI;
  // Seeded jitter added to the left start position and to the right (container) position (m).
  Box3 left_start_jitter{Eigen::Vector3d(-0.02, -0.02, -0.02), Eigen::Vector3d(0.02, 0.02, 0.02)};
  Box3 container_jitter{Eigen::Vector3d(-0.03, -0.03, 0), Eigen::Vector3d(0.03, 0.03, 0)};
  // Time the balls settle in the still cup before an episode starts (s).
  double settle_s = 0.8;
};

struct ReachSpec {
  // Table: top centre in base_link (m) and its size x, y (m); height is the top's z.
  Eigen::Vector2d table_center_xy = Eigen::Vector2d(0.75, 0.0);
  Eigen::Vector2d table_size_xy = Eigen::Vector2d(0.8, 1.2);
  double table_height_m = 0.7;
  // The tool starts at the table edge nearest the robot, this high above the top (m), jittered.
  // Pitched 45 degrees down so the forearm stays above the table; within the left arm's reach.
  XyzRpy start_base = (XyzRpy() << 0.5, 0.3, 0.85, 0, M_PI / 4, 0).finished();
  Box3 start_jitter{Eigen::Vector3d(-0.02, -0.02, -0.01), Eigen::Vector3d(0.02, 0.02, 0.01)};
  // Red cube (target, edge m), purple bowl (avoid, radius m), green cube (visit, edge m); their
  // centres' x, y ranges in base_link; they stand on the table.
  double red_cube_size_m = 0.04;
  Box3 red_cube_range{Eigen::Vector3d(0.66, -0.16, 0), Eigen::Vector3d(0.74, -0.08, 0)};
  double bowl_radius_m = 0.1;
  double bowl_height_m = 0.05;
  // Around the middle of the straight start-to-target line, so going straight violates it.
  Box3 bowl_range{Eigen::Vector3d(0.57, 0.06, 0), Eigen::Vector3d(0.63, 0.12, 0)};
  double green_cube_size_m = 0.04;
  Box3 green_cube_range{Eigen::Vector3d(0.62, 0.3, 0), Eigen::Vector3d(0.72, 0.4, 0)};
  // A trajectory "reaches" the red cube if the tool ends closer than this (m).
  double reach_tolerance_m = 0.02;
};

struct SceneSpec {
  Task task = Task::kPour;
  double torso_lift_m = 0.15;  // PR-2 torso_lift_joint (m), [0, 0.33], as RobotMjcfOptions
  double episode_duration_s = 5.0;
  int episode_samples = 100;  // 100 over 5 s: the 20 Hz of the demonstrations
  double timestep_s = 0.002;
  PourSpec pour;
  ReachSpec reach;

  /// Throws InvalidSceneSpec naming the bad field, e.g.
  /// "SceneSpec.pour.ball_count: expected >= 1, got 0".
  void Validate() const;
};

/// What SceneSpec::Validate throws: the message, and its parts as data, so a reader of a scene
/// file can point at the field's place without reading the message back.
class InvalidSceneSpec : public base::InputError {
 public:
  /// `field`: the path below SceneSpec, e.g. "pour.ball_count", "reach.table_size_xy[1]".
  InvalidSceneSpec(const std::string& field, const std::string& expected, const std::string& got)
      : base::InputError("SceneSpec." + field + ": expected " + expected + ", got " + got),
        field_(field),
        expected_(expected),
        got_(got) {}

  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }
  const std::string& got() const { return got_; }

 private:
  std::string field_, expected_, got_;
};

/// A concrete placement drawn from a spec. Poses are tool poses in the torso frame; positions
/// are in the torso frame too (`world_from_torso` converts).
struct SceneLayout {
  std::uint64_t seed = 0;
  Eigen::Vector3d world_from_torso = Eigen::Vector3d::Zero();  // torso origin in world (m)
  XyzRpy left_start = XyzRpy::Zero();  // left tool start (pour) / tool start (reach)
  // Pour.
  XyzRpy right_hold = XyzRpy::Zero();                   // right tool, holding the container
  Eigen::Vector3d container = Eigen::Vector3d::Zero();  // container frame origin
  // Reach: centres of the cubes and of the bowl (half its height above the table top).
  Eigen::Vector3d red_cube = Eigen::Vector3d::Zero();
  Eigen::Vector3d bowl = Eigen::Vector3d::Zero();
  Eigen::Vector3d green_cube = Eigen::Vector3d::Zero();
};

/// Torso origin in world for a torso lift (m) (the PR-2 base_footprint at the world origin).
Eigen::Vector3d WorldFromTorso(double torso_lift_m);
/// Converts a base_link position to the torso frame (sim/robot/pose.h TorsoInBaseLink).
Eigen::Vector3d TorsoFromBase(const Eigen::Vector3d& position_base, double torso_lift_m);

/// Uniform double in [lo, hi] from a 64-bit generator output; the same on every platform
/// (std::uniform_real_distribution is not).
double UniformFromBits(std::uint64_t bits, double lo, double hi);

/// Draws a layout: every ranged quantity uniformly within its range, from std::mt19937_64
/// seeded with `seed`. Same spec and seed, same layout, on every platform. Validates the spec.
SceneLayout SampleLayout(const SceneSpec& spec, std::uint64_t seed);

}  // namespace ltldmp::sim
