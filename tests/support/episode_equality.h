#pragma once
// Whether two simulated episodes are the same bit for bit: for the tests that run an episode
// twice (same seed, an observer that must change nothing, a recorder beside the plain run).
// Needs sim/ (the test target links ltldmp::sim, directly or through render or experiments);
// tests of learn/ must not include it.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "sim/tasks/episode.h"

namespace ltldmp::test {

namespace internal {

inline bool SameBits(double a, double b) {
  std::uint64_t x = 0;
  std::uint64_t y = 0;
  std::memcpy(&x, &a, sizeof(x));
  std::memcpy(&y, &b, sizeof(y));
  return x == y;
}

// Appends a line to `out` for each way `a` and `b` differ.
class EpisodeDiff {
 public:
  template <typename T>
  void Value(const std::string& field, const T& a, const T& b) {
    if (!(a == b)) out_ << "\n  " << field << ": " << a << " vs " << b;
  }
  void Number(const std::string& field, double a, double b) {
    if (!SameBits(a, b)) {
      out_.precision(17);
      out_ << "\n  " << field << ": " << a << " vs " << b;
    }
  }
  void Numbers(const std::string& field, const std::vector<double>& a,
               const std::vector<double>& b) {
    if (a.size() != b.size()) {
      out_ << "\n  " << field << ": " << a.size() << " vs " << b.size() << " values";
      return;
    }
    for (size_t i = 0; i < a.size(); ++i) {
      if (!SameBits(a[i], b[i])) {
        Number(field + "[" + std::to_string(i) + "] (the first that differs)", a[i], b[i]);
        return;
      }
    }
  }
  void Matrix(const std::string& field, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols()) {
      out_ << "\n  " << field << ": " << a.rows() << " x " << a.cols() << " vs " << b.rows()
           << " x " << b.cols();
      return;
    }
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      for (Eigen::Index c = 0; c < a.cols(); ++c) {
        if (!SameBits(a(r, c), b(r, c))) {
          Number(field + "(" + std::to_string(r) + ", " + std::to_string(c) +
                     ") (the first that differs)",
                 a(r, c), b(r, c));
          return;
        }
      }
    }
  }
  std::string Text() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

}  // namespace internal

// Success if `a` and `b` agree bit for bit in everything the run determines: every field of
// sim::EpisodeResult except the wall-clock times (wall_seconds, step_seconds, settle_seconds).
// Otherwise the failure lists each field that differs with both values. A field added to
// EpisodeResult belongs here too. Use as EXPECT_TRUE(EpisodesBitEqual(a, b)).
inline ::testing::AssertionResult EpisodesBitEqual(const sim::EpisodeResult& a,
                                                   const sim::EpisodeResult& b) {
  internal::EpisodeDiff diff;
  diff.Value("completed", a.completed, b.completed);
  diff.Value("stop_reason", a.stop_reason, b.stop_reason);
  diff.Matrix("executed", a.executed, b.executed);
  diff.Numbers("tracking_error_m", a.tracking_error_m, b.tracking_error_m);
  diff.Number("max_tracking_error_m", a.max_tracking_error_m, b.max_tracking_error_m);
  diff.Value("saturated_steps", a.saturated_steps, b.saturated_steps);
  diff.Value("issues.size()", a.issues.size(), b.issues.size());
  for (size_t i = 0; i < a.issues.size() && i < b.issues.size(); ++i) {
    const std::string issue = "issues[" + std::to_string(i) + "]";
    diff.Value(issue + ".sample", a.issues[i].sample, b.issues[i].sample);
    diff.Value(issue + ".what", a.issues[i].what, b.issues[i].what);
  }
  diff.Number("sim_seconds", a.sim_seconds, b.sim_seconds);
  diff.Value("pour.balls_total", a.pour.balls_total, b.pour.balls_total);
  diff.Value("pour.balls_in_container", a.pour.balls_in_container, b.pour.balls_in_container);
  diff.Value("pour.balls_spilled", a.pour.balls_spilled, b.pour.balls_spilled);
  diff.Value("pour.balls_in_cup", a.pour.balls_in_cup, b.pour.balls_in_cup);
  diff.Number("reach.final_target_distance_m", a.reach.final_target_distance_m,
              b.reach.final_target_distance_m);
  diff.Value("reach.reached_target", a.reach.reached_target, b.reach.reached_target);
  diff.Number("reach.min_bowl_distance_m", a.reach.min_bowl_distance_m,
              b.reach.min_bowl_distance_m);
  diff.Number("reach.bowl_clearance_m", a.reach.bowl_clearance_m, b.reach.bowl_clearance_m);
  diff.Number("reach.min_green_distance_m", a.reach.min_green_distance_m,
              b.reach.min_green_distance_m);
  diff.Value("reach.visited_green", a.reach.visited_green, b.reach.visited_green);
  const std::string text = diff.Text();
  if (text.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the episodes differ in:" << text;
}

}  // namespace ltldmp::test
