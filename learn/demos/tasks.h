#pragma once
// The four 2-D tasks of the paper (section IV-A) and generators of their demonstrations, made
// the way the authors' data_gen/curve_funcs.py made them: a cubic spline from a start near
// (0, 0) through an attractor o1 to a goal near (1, 1), resampled to T points equally spaced in
// arc length, with objects placed so that the demonstration VIOLATES the task's specification
// (the specification is what the learner adds):
//
//   avoid   o2 lies within 0.05 of the attractor, so the curve passes too close to it;
//           paper G(norm(p - o2)^2 >= 0.1), authors' code G(norm(p - o2) > 0.1).
//   patrol  o2 and o3 lie 0.05-0.1 off the curve (left of it at 25% of its length, right of
//           it at 75%), so the curve misses both; F(p == o2) & F(p == o3).
//   steady  a sine wobble of amplitude 0.2 in y (two periods over the length) is added to a
//           curve that runs left to right around y = 0.5, so it leaves the band;
//           G(p[1] >= 0.25 & p[1] <= 0.75).
//   slow    the curve is traversed slowly at both ends and fast in the middle, so steps in the
//           middle are longer than the speed limit; paper G(norm(d(p)) <= 0.015), authors'
//           code G(norm(d(p)) < 0.01).
//
// Differences from the authors' script, on purpose: the spline is a natural cubic spline
// parameterised by chord length (theirs: scipy's not-a-knot spline over uniform knot times,
// which for three knots is a parabola), the resampling is exact in arc length (theirs: a
// greedy walk), o2 for "avoid" is uniform in the disc of radius 0.05 around o1 (theirs:
// o1 + U[0, 0.05)^2, always up-right), the patrol offsets are along the curve's normal with a
// length in [0.05, 0.1] (theirs: [0.05, 0.1] per axis, up-left and down-right), patrol uses
// one attractor (theirs: two), and the slow time warp is smooth (theirs: three pieces with 40,
// 20 and 40 samples). The boxes are theirs, including the steady task's own start, goal and
// attractor boxes: with a start near (0, 0) the band 0.25 <= y <= 0.75 could not hold at the
// first sample, which a DMP cannot move.

#include <Eigen/Core>
#include <array>
#include <random>
#include <string_view>
#include <vector>

#include "base/input_error.h"
#include "learn/demos/scene.h"

namespace ltldmp::learn::demos {

enum class Task { kAvoid, kPatrol, kSteady, kSlow };

// Which form of a task's specification: the paper's text, or what the authors' code
// evaluated (they differ for avoid and slow only).
enum class SpecVariant { kPaper, kAuthors };

// All tasks, in the paper's order.
inline constexpr std::array<Task, 4> kAllTasks = {Task::kAvoid, Task::kPatrol, Task::kSteady,
                                                  Task::kSlow};

// "avoid", "patrol", "steady", "slow".
std::string_view TaskName(Task task);
// Inverse of TaskName (exact, lower case). Throws base::InputError naming the bad value
// and listing the valid ones.
Task ParseTask(std::string_view name);

// "paper", "authors".
std::string_view SpecVariantName(SpecVariant variant);
// Inverse of SpecVariantName. Throws base::InputError listing the valid names.
SpecVariant ParseSpecVariant(std::string_view name);

// The task's specification in the formula syntax of learn/ltl, over the signal `p` (T x 2)
// and the constants `start`, `goal`, `o1`, `o2`, `o3` (see scene.h).
std::string_view SpecText(Task task, SpecVariant variant = SpecVariant::kPaper);

// One demonstration: the scene (the network's input) and the demonstrated trajectory.
struct Demonstration {
  Scene2d scene;
  Eigen::MatrixXd trajectory;  // T x 2, row t = (x, y) at sample t
};

// An axis-aligned box [lo, hi] (component-wise; lo == hi fixes that coordinate).
struct Box2d {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = Eigen::Vector2d::Ones();
};

// How demonstrations are generated. Defaults reproduce the authors' ranges (see the top of
// this file); lengths are in the units of the unit square.
struct GeneratorOptions {
  // Start, goal and attractor o1 of avoid, patrol and slow.
  Box2d start_box{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, 0.1)};
  Box2d goal_box{Eigen::Vector2d(0.9, 0.9), Eigen::Vector2d(1.0, 1.0)};
  Box2d attractor_box{Eigen::Vector2d(0.25, 0.25), Eigen::Vector2d(0.8, 0.8)};
  // The steady task's: left edge around y = 0.5 to right edge around y = 0.5.
  Box2d steady_start_box{Eigen::Vector2d(0.0, 0.45), Eigen::Vector2d(0.0, 0.55)};
  Box2d steady_goal_box{Eigen::Vector2d(1.0, 0.4), Eigen::Vector2d(1.0, 0.6)};
  Box2d steady_attractor_box{Eigen::Vector2d(0.2, 0.3), Eigen::Vector2d(0.4, 0.7)};
  // Objects the specification does not use (o3 of avoid; o2, o3 of steady and slow).
  Box2d distractor_box{Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(0.9, 0.9)};

  // avoid: o2 uniform in the disc of this radius around o1 (> 0).
  double avoid_radius = 0.05;
  // patrol: o2 and o3 at arc-length fractions patrol_fractions of the demonstration (the
  // nearest sample), offset along the curve's normal (o2 to the left, o3 to the right) by a
  // length uniform in [patrol_offset_min, patrol_offset_max]. A scene in which another part
  // of the curve comes closer than patrol_offset_min to o2 or o3 is redrawn, so the
  // demonstration misses both by a distance in [patrol_offset_min, patrol_offset_max].
  std::array<double, 2> patrol_fractions = {0.25, 0.75};
  double patrol_offset_min = 0.05;
  double patrol_offset_max = 0.1;
  // steady: y += wobble_amplitude * sin(2 pi wobble_periods u), u the arc-length fraction of
  // the spline (an integer number of periods keeps start and goal in place).
  double wobble_amplitude = 0.2;
  int wobble_periods = 2;
  // slow: the time warp of FastMiddleFractions (curves.h), speed (1 -+ slow_contrast) times
  // the mean at the ends / in the middle; in [0, 1).
  double slow_contrast = 0.5;
  // Points of the dense spline sampling that is resampled to the demonstration (>= 2).
  int dense_samples = 10000;

  // Throws base::InputError naming the first bad field (e.g. "GeneratorOptions.goal_box:
  // lo must be <= hi component-wise, got lo (1, 0.9), hi (0.9, 1)").
  void Validate() const;
};

// One demonstration of `task` with `samples` >= 2 points, from `rng` (the only source of
// randomness: the same generator state gives the same demonstration, bit for bit, on every
// platform, since the uniform numbers are taken from the raw 64-bit outputs rather than from a
// std:: distribution). Draws, in order: start, goal, o1, then the task's own values (see
// GeneratorOptions), then the unused objects. Throws base::InputError for samples < 2
// or invalid options, std::runtime_error if a patrol scene could not be placed in 1000 draws
// (only with extreme options).
Demonstration GenerateDemonstration(Task task, int samples, std::mt19937_64& rng,
                                    const GeneratorOptions& options = {});

// `count` >= 0 demonstrations, drawn one after the other from `rng`.
std::vector<Demonstration> GenerateDemonstrations(Task task, int count, int samples,
                                                  std::mt19937_64& rng,
                                                  const GeneratorOptions& options = {});

}  // namespace ltldmp::learn::demos
