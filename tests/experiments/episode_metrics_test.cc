#include "experiments/episode_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/robot/robot_kind.h"
#include "experiments/robot/scene_config.h"

namespace ltldmp::experiments {
namespace {

constexpr const char* kPourScene = LTLDMP_SCENES_DIR "/pour.yaml";
constexpr const char* kReachScene = LTLDMP_SCENES_DIR "/reach.yaml";

std::vector<std::string> Keys(const JsonObject& object) {
  std::vector<std::string> keys;
  for (const auto& member : object) keys.push_back(member.first);
  return keys;
}

TEST(EpisodeMetrics, KeysAndColumnsAreUniqueAndEveryRowHasOne) {
  std::set<std::string_view> keys, columns;
  for (const EpisodeMetric& metric : EpisodeMetrics()) {
    EXPECT_FALSE(metric.key.empty() && metric.column.empty()) << metric.description;
    if (!metric.key.empty()) {
      EXPECT_TRUE(keys.insert(metric.key).second) << metric.key;
    }
    if (!metric.column.empty()) {
      EXPECT_TRUE(columns.insert(metric.column).second) << metric.column;
    }
    EXPECT_FALSE(metric.description.empty());
  }
}

TEST(EpisodeMetrics, TheRobotKindHasEveryColumnInTableOrder) {
  const std::vector<std::string> robot = robot::RobotKind().metrics;
  size_t last = 0;
  for (const EpisodeMetric& metric : EpisodeMetrics()) {
    if (metric.column.empty()) continue;
    const auto found = std::find(robot.begin(), robot.end(), metric.column);
    ASSERT_NE(found, robot.end()) << metric.column;
    const size_t at = static_cast<size_t>(found - robot.begin());
    EXPECT_GE(at, last) << metric.column;
    last = at;
  }
}

TEST(EpisodeMetrics, DocsTableIsTheSchemas) {
  std::ifstream file(LTLDMP_DOCS_DIR "/episode_metrics.md");
  ASSERT_TRUE(file) << "docs/episode_metrics.md is missing";
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find(EpisodeMetricsMarkdown()), std::string::npos)
      << "docs/episode_metrics.md does not hold the table of experiments/episode_metrics.cc; "
         "paste this one:\n"
      << EpisodeMetricsMarkdown();
}

// A result with every field set from the seed, so no reader can pass by reading a default.
sim::EpisodeResult RandomResult(std::mt19937_64& random) {
  std::uniform_real_distribution<double> uniform(0, 1);
  sim::EpisodeResult result;
  result.completed = random() % 2 == 0;
  result.stop_reason = result.completed ? "" : "MuJoCo warning " + std::to_string(random() % 100);
  result.planned_duration_s = 5 * uniform(random);
  result.executed_duration_s = result.planned_duration_s * (1 + uniform(random));
  result.peak_effort_ratio = uniform(random);
  for (int i = 0; i < static_cast<int>(random() % 5); ++i) {
    result.tracking_error_m.push_back(0.01 * uniform(random));
  }
  result.max_tracking_error_m = 0.02 * uniform(random);
  result.saturated_steps = static_cast<long>(random() % 1000);
  for (int i = 0; i < static_cast<int>(random() % 3); ++i) {
    result.issues.push_back({static_cast<int>(random() % 99), "issue " + std::to_string(i)});
  }
  result.sim_seconds = 10 * uniform(random);
  result.wall_seconds = 10 * uniform(random);
  result.pour.balls_total = 100;
  result.pour.balls_in_container = static_cast<int>(random() % 50);
  result.pour.balls_spilled = static_cast<int>(random() % 50);
  result.pour.balls_in_cup = 100 - result.pour.balls_in_container - result.pour.balls_spilled;
  result.reach.final_target_distance_m = uniform(random);
  result.reach.reached_target = random() % 2 == 0;
  result.reach.min_bowl_distance_m = uniform(random);
  result.reach.bowl_clearance_m = uniform(random) - 0.5;
  result.reach.min_green_distance_m = uniform(random);
  result.reach.visited_green = random() % 2 == 0;
  return result;
}

double Column(const char* column, const std::vector<sim::EpisodeResult>& results) {
  std::vector<const sim::EpisodeResult*> pointers;
  for (const sim::EpisodeResult& result : results) pointers.push_back(&result);
  return std::get<double>(AggregateColumn(EpisodeColumn(column), pointers));
}

TEST(EpisodeMetrics, ColumnsCombineScenesAsDocumented) {
  std::mt19937_64 random(41);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<sim::EpisodeResult> results;
    for (int i = 0; i < 1 + static_cast<int>(random() % 4); ++i) results.push_back(RandomResult(random));
    const double n = static_cast<double>(results.size());
    double spilled = 0, reached = 0, sim_seconds = 0, wall = 0, issues = 0, ratio = 0;
    double mean_error = 0;
    std::string first;
    for (const sim::EpisodeResult& r : results) {
      spilled += r.pour.balls_spilled;
      reached += r.reach.reached_target ? 1 : 0;
      sim_seconds += r.sim_seconds;
      wall += r.wall_seconds;
      issues += static_cast<double>(r.issues.size());
      ratio += r.executed_duration_s / r.planned_duration_s;
      double sum = 0;
      for (double e : r.tracking_error_m) sum += e;
      mean_error += r.tracking_error_m.empty() ? 0 : sum / static_cast<double>(r.tracking_error_m.size());
      if (first.empty() && !r.issues.empty()) {
        first = "sample " + std::to_string(r.issues[0].sample) + ": " + r.issues[0].what;
      }
      if (first.empty() && !r.completed) first = r.stop_reason;
    }
    EXPECT_EQ(Column("balls_spilled", results), spilled / n);
    EXPECT_EQ(Column("reached", results), reached / n);
    EXPECT_EQ(Column("sim_seconds", results), sim_seconds);
    EXPECT_EQ(Column("sim_wall_seconds", results), wall);
    EXPECT_EQ(Column("realtime_factor", results), sim_seconds / wall);
    EXPECT_EQ(Column("sim_issues", results), issues);
    EXPECT_EQ(Column("duration_ratio", results), ratio / n);
    EXPECT_EQ(Column("tracking_error_mean_m", results), mean_error / n);
    std::vector<const sim::EpisodeResult*> pointers;
    for (const sim::EpisodeResult& result : results) pointers.push_back(&result);
    EXPECT_EQ(std::get<std::string>(AggregateColumn(EpisodeColumn("first_issue"), pointers)),
              first);
  }
  EXPECT_TRUE(std::isnan(Column("balls_spilled", {})));
}

TEST(EpisodeMetrics, TheSummaryHasTheTasksKeysInOrder) {
  std::mt19937_64 random(7);
  const sim::EpisodeResult result = RandomResult(random);
  sim::PoseTrajectory trajectory;
  trajectory.duration_s = 2;
  trajectory.poses = Eigen::MatrixXd::Zero(3, 6);
  for (const char* path : {kPourScene, kReachScene}) {
    const sim::SceneSpec spec = robot::LoadSceneConfig(path);
    const sim::SceneLayout layout = sim::SampleLayout(spec, 5);
    EpisodeRecord record;
    record.result = &result;
    record.spec = &spec;
    record.layout = &layout;
    record.trajectory = &trajectory;
    record.carrier = sim::Carrier::kFloatingHands;
    const std::vector<std::string> keys = Keys(EpisodeSummary(record));
    const bool pour = spec.task == sim::Task::kPour;
    std::vector<std::string> expected = {"task", "seed", "carrier", "samples", "duration_s"};
    if (pour) {
      expected.insert(expected.end(),
                      {"balls_total", "balls_in_container", "balls_spilled", "balls_in_cup"});
    } else {
      expected.insert(expected.end(), {"final_target_distance_m", "reached_target",
                                       "min_bowl_distance_m", "bowl_clearance_m",
                                       "min_green_distance_m", "visited_green"});
    }
    expected.insert(expected.end(),
                    {"start_offset_m", "max_tracking_error_m", "saturated_steps",
                     "peak_effort_ratio", "planned_duration_s", "executed_duration_s",
                     "completed", "stop_reason", "issues", "sim_seconds", "wall_seconds",
                     "realtime_factor"});
    EXPECT_EQ(keys, expected) << path;
    const std::string json =
        FormatEpisodeJson(spec, layout, sim::Carrier::kFloatingHands, trajectory, result);
    EXPECT_NE(json.find("\"carrier\":\"floating_hands\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"seed\":5,"), std::string::npos) << json;
    const std::vector<std::string> task_keys = Keys(TaskMetrics(spec.task, result));
    EXPECT_EQ(task_keys, std::vector<std::string>(expected.begin() + 5,
                                                  expected.begin() + (pour ? 9 : 11)));
  }
}

TEST(EpisodeMetrics, IssuesAreSampleWhatObjects) {
  EXPECT_EQ(FormatJson(IssuesJson({{3, "IK: 0.2 m off"}, {7, "torque \"limit\""}})),
            R"([{"sample":3,"what":"IK: 0.2 m off"},{"sample":7,"what":"torque \"limit\""}])");
  EXPECT_EQ(FormatJson(IssuesJson({})), "[]");
}

TEST(EpisodeMetrics, NumberOfReadsNumbersCountsAndFlags) {
  EXPECT_EQ(NumberOf(JsonValue(true)), 1.0);
  EXPECT_EQ(NumberOf(JsonValue(false)), 0.0);
  EXPECT_EQ(NumberOf(JsonValue(42)), 42.0);
  EXPECT_EQ(NumberOf(JsonValue(2.5)), 2.5);
  EXPECT_TRUE(std::isnan(NumberOf(JsonValue(nullptr))));
}

}  // namespace
}  // namespace ltldmp::experiments
