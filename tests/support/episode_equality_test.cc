#include "tests/support/episode_equality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ltldmp::test {
namespace {

using ::testing::HasSubstr;

// A result with every field set to something other than its default.
sim::EpisodeResult Example() {
  sim::EpisodeResult r;
  r.completed = true;
  r.stop_reason = "done";
  r.executed = Eigen::MatrixXd::Constant(3, 6, 0.25);
  r.tracking_error_m = {0.001, 0.002, 0.003};
  r.max_tracking_error_m = 0.003;
  r.saturated_steps = 4;
  r.issues = {{2, "joint limit"}};
  r.sim_seconds = 3.5;
  r.wall_seconds = 1.0;
  r.step_seconds = 0.5;
  r.settle_seconds = 0.25;
  r.pour = {100, 90, 6, 4};
  r.reach.final_target_distance_m = 0.01;
  r.reach.reached_target = true;
  r.reach.min_bowl_distance_m = 0.2;
  r.reach.bowl_clearance_m = 0.1;
  r.reach.min_green_distance_m = 0.3;
  r.reach.visited_green = true;
  return r;
}

TEST(EpisodesBitEqual, EqualResultsAndOtherWallClockTimesAreEqual) {
  const sim::EpisodeResult a = Example();
  sim::EpisodeResult b = Example();
  EXPECT_TRUE(EpisodesBitEqual(a, b));
  b.wall_seconds = 9;
  b.step_seconds = 9;
  b.settle_seconds = 9;
  EXPECT_TRUE(EpisodesBitEqual(a, b));
}

TEST(EpisodesBitEqual, EveryOtherFieldThatDiffersIsNamed) {
  const std::vector<std::pair<std::string, std::function<void(sim::EpisodeResult&)>>> changes = {
      {"completed", [](sim::EpisodeResult& r) { r.completed = false; }},
      {"stop_reason", [](sim::EpisodeResult& r) { r.stop_reason = "warning"; }},
      {"executed(2, 5)", [](sim::EpisodeResult& r) { r.executed(2, 5) = std::nextafter(0.25, 1); }},
      {"executed: 3 x 6 vs 2 x 6", [](sim::EpisodeResult& r) { r.executed.resize(2, 6); }},
      {"tracking_error_m[1]", [](sim::EpisodeResult& r) { r.tracking_error_m[1] = 0.0021; }},
      {"tracking_error_m: 3 vs 2", [](sim::EpisodeResult& r) { r.tracking_error_m.pop_back(); }},
      {"max_tracking_error_m", [](sim::EpisodeResult& r) { r.max_tracking_error_m = 0.004; }},
      {"saturated_steps", [](sim::EpisodeResult& r) { r.saturated_steps = 5; }},
      {"issues.size()", [](sim::EpisodeResult& r) { r.issues.clear(); }},
      {"issues[0].sample", [](sim::EpisodeResult& r) { r.issues[0].sample = 3; }},
      {"issues[0].what", [](sim::EpisodeResult& r) { r.issues[0].what = "other"; }},
      {"sim_seconds", [](sim::EpisodeResult& r) { r.sim_seconds = 3.25; }},
      {"pour.balls_total", [](sim::EpisodeResult& r) { r.pour.balls_total = 99; }},
      {"pour.balls_in_container", [](sim::EpisodeResult& r) { r.pour.balls_in_container = 89; }},
      {"pour.balls_spilled", [](sim::EpisodeResult& r) { r.pour.balls_spilled = 7; }},
      {"pour.balls_in_cup", [](sim::EpisodeResult& r) { r.pour.balls_in_cup = 5; }},
      {"reach.final_target_distance_m",
       [](sim::EpisodeResult& r) { r.reach.final_target_distance_m = 0.02; }},
      {"reach.reached_target", [](sim::EpisodeResult& r) { r.reach.reached_target = false; }},
      {"reach.min_bowl_distance_m", [](sim::EpisodeResult& r) { r.reach.min_bowl_distance_m = 0; }},
      {"reach.bowl_clearance_m", [](sim::EpisodeResult& r) { r.reach.bowl_clearance_m = 0; }},
      {"reach.min_green_distance_m",
       [](sim::EpisodeResult& r) { r.reach.min_green_distance_m = 0; }},
      {"reach.visited_green", [](sim::EpisodeResult& r) { r.reach.visited_green = false; }},
  };
  for (const auto& [field, change] : changes) {
    sim::EpisodeResult b = Example();
    change(b);
    const ::testing::AssertionResult result = EpisodesBitEqual(Example(), b);
    EXPECT_FALSE(result) << field;
    EXPECT_THAT(result.message(), HasSubstr(field));
  }
}

TEST(EpisodesBitEqual, ComparesBitsNotValues) {
  sim::EpisodeResult a = Example();
  sim::EpisodeResult b = Example();
  a.sim_seconds = b.sim_seconds = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(EpisodesBitEqual(a, b));  // the same NaN is the same result
  a.executed(0, 0) = 0.0;
  b.executed(0, 0) = -0.0;
  EXPECT_FALSE(EpisodesBitEqual(a, b));
}

}  // namespace
}  // namespace ltldmp::test
