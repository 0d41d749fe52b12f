#include "experiments/episode_metrics.h"

#include <cmath>
#include <cstdint>

#include "base/check.h"
#include "base/name_table.h"

namespace ltldmp::experiments {
namespace {

using Record = EpisodeRecord;

const sim::EpisodeResult& R(const Record& record) { return *record.result; }

JsonValue Count(long value) { return JsonValue(static_cast<std::int64_t>(value)); }

double MeanOf(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

double RealtimeFactor(double sim_seconds, double wall_seconds) {
  return wall_seconds > 0 ? sim_seconds / wall_seconds : 0.0;
}

std::string FirstIssue(const sim::EpisodeResult& result) {
  if (!result.issues.empty()) {
    return "sample " + std::to_string(result.issues.front().sample) + ": " +
           result.issues.front().what;
  }
  return result.completed ? std::string() : result.stop_reason;
}

constexpr MetricTask kAny = MetricTask::kAny;
constexpr MetricTask kPour = MetricTask::kPour;
constexpr MetricTask kReach = MetricTask::kReach;
constexpr Aggregate kMean = Aggregate::kMean;

// One row per metric: a table, not logic, as long as the list of what an episode reports.
std::vector<EpisodeMetric> MakeTable() {
  return {
      {"task", "", kMean, "", kAny, "the scene's task: pour or reach",
       [](const Record& r) -> JsonValue { return sim::TaskName(r.spec->task); }},
      {"seed", "", kMean, "", kAny, "the layout's seed",
       [](const Record& r) -> JsonValue { return r.layout->seed; }},
      {"carrier", "", kMean, "", kAny, "what carried the tool: pr2 or floating_hands",
       [](const Record& r) -> JsonValue {
         return std::string(base::NameOf(sim::kCarrierNames, r.carrier));
       }},
      {"samples", "", kMean, "", kAny, "samples of the trajectory run",
       [](const Record& r) { return Count(r.trajectory->poses.rows()); }},
      {"duration_s", "", kMean, "s", kAny, "the trajectory's duration (its last t)",
       [](const Record& r) -> JsonValue { return r.trajectory->duration_s; }},
      {"balls_total", "", kMean, "", kPour, "balls in the scene",
       [](const Record& r) { return Count(R(r).pour.balls_total); }},
      {"balls_in_container", "balls_in_container", kMean, "", kPour,
       "balls inside the container at the end",
       [](const Record& r) { return Count(R(r).pour.balls_in_container); }},
      {"balls_spilled", "balls_spilled", kMean, "", kPour,
       "balls neither in the cup nor in the container at the end",
       [](const Record& r) { return Count(R(r).pour.balls_spilled); }},
      {"balls_in_cup", "balls_in_cup", kMean, "", kPour, "balls still in the cup at the end",
       [](const Record& r) { return Count(R(r).pour.balls_in_cup); }},
      {"final_target_distance_m", "target_distance_m", kMean, "m", kReach,
       "tool to the red cube's centre at the end",
       [](const Record& r) -> JsonValue { return R(r).reach.final_target_distance_m; }},
      {"reached_target", "reached", kMean, "", kReach,
       "the final distance is below the scene's reach tolerance (column: share of scenes)",
       [](const Record& r) -> JsonValue { return R(r).reach.reached_target; }},
      {"min_bowl_distance_m", "bowl_distance_m", kMean, "m", kReach,
       "closest approach of the tool to the bowl's centre",
       [](const Record& r) -> JsonValue { return R(r).reach.min_bowl_distance_m; }},
      {"bowl_clearance_m", "", kMean, "m", kReach,
       "min_bowl_distance_m minus the bowl's radius (< 0: inside)",
       [](const Record& r) -> JsonValue { return R(r).reach.bowl_clearance_m; }},
      {"min_green_distance_m", "green_distance_m", kMean, "m", kReach,
       "closest approach of the tool to the green cube's centre",
       [](const Record& r) -> JsonValue { return R(r).reach.min_green_distance_m; }},
      {"visited_green", "visited", kMean, "", kReach,
       "the closest approach is below the reach tolerance (column: share of scenes)",
       [](const Record& r) -> JsonValue { return R(r).reach.visited_green; }},
      {"start_offset_m", "", kMean, "m", kAny,
       "the trajectory's first position to the layout's start position",
       [](const Record& r) -> JsonValue {
         return (r.trajectory->poses.row(0).head<3>().transpose() -
                 r.layout->left_start.head<3>())
             .norm();
       }},
      {"max_tracking_error_m", "tracking_error_m", kMean, "m", kAny,
       "largest distance between the commanded and the executed tool position at a sample",
       [](const Record& r) -> JsonValue { return R(r).max_tracking_error_m; }},
      {"", "tracking_error_mean_m", kMean, "m", kAny,
       "mean distance between the commanded and the executed tool position over the samples",
       [](const Record& r) -> JsonValue { return MeanOf(R(r).tracking_error_m); }},
      {"saturated_steps", "saturated_steps", kMean, "", kAny,
       "PR-2: physics steps in which the controller asked more than an effort limit",
       [](const Record& r) { return Count(R(r).saturated_steps); }},
      {"peak_effort_ratio", "peak_effort_ratio", kMean, "", kAny,
       "PR-2: largest motor torque asked, in magnitude, over its effort limit (1: at the limit)",
       [](const Record& r) -> JsonValue { return R(r).peak_effort_ratio; }},
      {"planned_duration_s", "planned_duration_s", kMean, "s", kAny,
       "the trajectory's duration as planned",
       [](const Record& r) -> JsonValue { return R(r).planned_duration_s; }},
      {"executed_duration_s", "executed_duration_s", kMean, "s", kAny,
       "how long the motion took (retimed: within the arm's limits, never faster than planned)",
       [](const Record& r) -> JsonValue { return R(r).executed_duration_s; }},
      {"", "duration_ratio", kMean, "", kAny, "executed over planned duration",
       [](const Record& r) -> JsonValue {
         return R(r).planned_duration_s > 0
                    ? R(r).executed_duration_s / R(r).planned_duration_s
                    : std::nan("");
       }},
      {"completed", "completed", kMean, "", kAny,
       "the run was not stopped early by MuJoCo (column: share of scenes)",
       [](const Record& r) -> JsonValue { return R(r).completed; }},
      {"stop_reason", "", kMean, "", kAny, "why the run stopped early; null when completed",
       [](const Record& r) -> JsonValue {
         return R(r).completed ? JsonValue(nullptr) : JsonValue(R(r).stop_reason);
       }},
      {"issues", "", kMean, "", kAny,
       "what went wrong where, [{\"sample\": I, \"what\": TEXT}, ...] (IK, torque limits)",
       [](const Record& r) -> JsonValue { return IssuesJson(R(r).issues); }},
      {"", "sim_issues", Aggregate::kSum, "", kAny, "issues, summed over the scenes",
       [](const Record& r) { return Count(static_cast<long>(R(r).issues.size())); }},
      {"", "first_issue", Aggregate::kFirstText, "", kAny,
       "the first scene's first issue (\"sample I: TEXT\"), else its stop reason, else empty",
       [](const Record& r) -> JsonValue { return FirstIssue(R(r)); }},
      {"sim_seconds", "sim_seconds", Aggregate::kSum, "s", kAny,
       "simulated time, the hold included",
       [](const Record& r) -> JsonValue { return R(r).sim_seconds; }},
      {"wall_seconds", "sim_wall_seconds", Aggregate::kSum, "s", kAny,
       "wall-clock time of the run, the initial state included (depends on the machine)",
       [](const Record& r) -> JsonValue { return R(r).wall_seconds; }},
      {"realtime_factor", "realtime_factor", Aggregate::kRealtimeFactor, "", kAny,
       "simulated over wall seconds (depends on the machine)",
       [](const Record& r) -> JsonValue {
         return RealtimeFactor(R(r).sim_seconds, R(r).wall_seconds);
       }},
  };
}

bool InTask(const EpisodeMetric& metric, sim::Task task) {
  switch (metric.task) {
    case MetricTask::kAny:
      return true;
    case MetricTask::kPour:
      return task == sim::Task::kPour;
    case MetricTask::kReach:
      return task == sim::Task::kReach;
  }
  return false;
}

// How docs/episode_metrics.md names the tasks and the ways a column combines scenes.
constexpr base::Named<MetricTask> kMetricTaskNames[] = {
    {"both", MetricTask::kAny}, {"pour", MetricTask::kPour}, {"reach", MetricTask::kReach}};
constexpr base::Named<Aggregate> kAggregateNames[] = {{"mean", Aggregate::kMean},
                                                      {"sum", Aggregate::kSum},
                                                      {"first", Aggregate::kFirstText},
                                                      {"ratio of sums", Aggregate::kRealtimeFactor}};

std::string Code(std::string_view text) {
  return text.empty() ? std::string() : "`" + std::string(text) + "`";
}

}  // namespace

const std::vector<EpisodeMetric>& EpisodeMetrics() {
  static const std::vector<EpisodeMetric> table = MakeTable();
  return table;
}

const EpisodeMetric& EpisodeColumn(std::string_view column) {
  for (const EpisodeMetric& metric : EpisodeMetrics()) {
    if (metric.column == column) return metric;
  }
  LTLDMP_DEMAND(!"EpisodeColumn: no episode metric has this results.csv column");
  return EpisodeMetrics().front();
}

JsonObject EpisodeSummary(const EpisodeRecord& record) {
  LTLDMP_DEMAND(record.result != nullptr && record.spec != nullptr && record.layout != nullptr &&
                record.trajectory != nullptr);
  JsonObject summary;
  for (const EpisodeMetric& metric : EpisodeMetrics()) {
    if (metric.key.empty() || !InTask(metric, record.spec->task)) continue;
    summary.emplace_back(std::string(metric.key), metric.read(record));
  }
  return summary;
}

std::string FormatEpisodeJson(const sim::SceneSpec& spec, const sim::SceneLayout& layout,
                              sim::Carrier carrier, const sim::PoseTrajectory& trajectory,
                              const sim::EpisodeResult& result) {
  EpisodeRecord record;
  record.result = &result;
  record.spec = &spec;
  record.layout = &layout;
  record.trajectory = &trajectory;
  record.carrier = carrier;
  return FormatJson(EpisodeSummary(record));
}

JsonObject TaskMetrics(sim::Task task, const sim::EpisodeResult& result) {
  EpisodeRecord record;
  record.result = &result;
  JsonObject metrics;
  for (const EpisodeMetric& metric : EpisodeMetrics()) {
    if (metric.key.empty() || metric.task == MetricTask::kAny || !InTask(metric, task)) continue;
    metrics.emplace_back(std::string(metric.key), metric.read(record));
  }
  return metrics;
}

JsonArray IssuesJson(const std::vector<sim::EpisodeIssue>& issues) {
  JsonArray array;
  array.reserve(issues.size());
  for (const sim::EpisodeIssue& issue : issues) {
    array.emplace_back(JsonObject{{"sample", issue.sample}, {"what", issue.what}});
  }
  return array;
}

double NumberOf(const JsonValue& value) {
  struct Number {
    double operator()(std::nullptr_t) const { return std::nan(""); }
    double operator()(bool v) const { return v ? 1.0 : 0.0; }
    double operator()(std::int64_t v) const { return static_cast<double>(v); }
    double operator()(std::uint64_t v) const { return static_cast<double>(v); }
    double operator()(double v) const { return v; }
    double operator()(const std::string&) const { return NotANumber(); }
    double operator()(const JsonArray&) const { return NotANumber(); }
    double operator()(const JsonObject&) const { return NotANumber(); }
    static double NotANumber() {
      LTLDMP_DEMAND(!"NumberOf: a text, array or object metric has no number");
      return 0;
    }
  };
  return std::visit(Number{}, value.variant());
}

std::variant<double, std::string> AggregateColumn(
    const EpisodeMetric& metric, const std::vector<const sim::EpisodeResult*>& results) {
  LTLDMP_DEMAND(!metric.column.empty());
  EpisodeRecord record;
  switch (metric.aggregate) {
    case Aggregate::kMean:
    case Aggregate::kSum: {
      double sum = 0;
      for (const sim::EpisodeResult* result : results) {
        record.result = result;
        sum += NumberOf(metric.read(record));
      }
      if (metric.aggregate == Aggregate::kSum) return sum;
      return results.empty() ? std::nan("") : sum / static_cast<double>(results.size());
    }
    case Aggregate::kFirstText:
      for (const sim::EpisodeResult* result : results) {
        record.result = result;
        const JsonValue value = metric.read(record);
        const std::string* text = std::get_if<std::string>(&value.variant());
        LTLDMP_DEMAND(text != nullptr);
        if (!text->empty()) return *text;
      }
      return std::string();
    case Aggregate::kRealtimeFactor: {
      double sim_seconds = 0, wall_seconds = 0;
      for (const sim::EpisodeResult* result : results) {
        sim_seconds += result->sim_seconds;
        wall_seconds += result->wall_seconds;
      }
      return RealtimeFactor(sim_seconds, wall_seconds);
    }
  }
  return std::nan("");
}

std::string EpisodeMetricsMarkdown() {
  std::string text =
      "| JSON / Python key | results.csv column (over a run's scenes) | unit | task | what it is "
      "|\n|---|---|---|---|---|\n";
  for (const EpisodeMetric& metric : EpisodeMetrics()) {
    const std::string column =
        metric.column.empty()
            ? std::string()
            : Code(metric.column) + " (" + std::string(base::NameOf(kAggregateNames, metric.aggregate)) + ")";
    text += "| " + Code(metric.key) + " | " + column + " | " + std::string(metric.unit) + " | " +
            std::string(base::NameOf(kMetricTaskNames, metric.task)) + " | " + std::string(metric.description) + " |\n";
  }
  return text;
}

}  // namespace ltldmp::experiments
