#pragma once
// The one table of what an episode reports: every metric's JSON key (`ltldmp sim --json`, the
// Python dicts of ltldmp.sim), its column in the robot experiments' results.csv, its unit, its
// description and how it is read from the result. The CLI's JSON, the Python dicts, the runner's
// columns and docs/episode_metrics.md are all made from it, so they cannot drift apart.
//
// Where a JSON key and a results.csv column name the same fact under two names
// (max_tracking_error_m is the column tracking_error_m), both names are kept: result files in
// the repository and in users' folders use them.

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "experiments/json_output.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::experiments {

/// What an episode's metrics are read from. The result alone gives every results.csv column;
/// the JSON's fields about the run (task, seed, carrier, samples, start offset) also need what
/// was run, so `spec`, `layout` and `trajectory` are set for EpisodeSummary.
struct EpisodeRecord {
  const sim::EpisodeResult* result = nullptr;
  const sim::SceneSpec* spec = nullptr;
  const sim::SceneLayout* layout = nullptr;
  const sim::PoseTrajectory* trajectory = nullptr;
  sim::Carrier carrier = sim::Carrier::kPr2;
};

/// Which scenes a metric exists in.
enum class MetricTask { kAny, kPour, kReach };

/// How a results.csv column combines a run's executed scenes (a run may execute several).
enum class Aggregate {
  kMean,            // the mean (Booleans as 1 and 0)
  kSum,             // the sum
  kFirstText,       // the first non-empty text
  kRealtimeFactor,  // simulated over wall seconds, each summed over the scenes
};

struct EpisodeMetric {
  std::string_view key;     // JSON / Python key; empty: a results.csv column only
  std::string_view column;  // results.csv column of the robot experiments; empty: JSON only
  Aggregate aggregate;      // for the column
  std::string_view unit;    // "m", "s", "" for counts, flags and text
  MetricTask task;
  std::string_view description;
  JsonValue (*read)(const EpisodeRecord& record);
};

/// Every metric, in the order of the JSON and of the results.csv columns.
const std::vector<EpisodeMetric>& EpisodeMetrics();

/// The metric whose results.csv column is `column`; LTLDMP_DEMAND that there is one (callers
/// name columns in code).
const EpisodeMetric& EpisodeColumn(std::string_view column);

/// The JSON object of an episode (`ltldmp sim --json`, ltldmp.sim.run_episode): the metrics
/// with a key that exist in `record.spec`'s task, in table order. `record` must be complete.
JsonObject EpisodeSummary(const EpisodeRecord& record);

/// EpisodeSummary as one JSON object on one line: what `ltldmp sim --json` prints. Numbers are
/// the shortest text that reads back as the same double, whatever the process's locale.
std::string FormatEpisodeJson(const sim::SceneSpec& spec, const sim::SceneLayout& layout,
                              sim::Carrier carrier, const sim::PoseTrajectory& trajectory,
                              const sim::EpisodeResult& result);

/// The metrics of `task` that only that task has (balls for pour, distances for reach), read
/// from `result`: what the step-wise environments report as they go.
JsonObject TaskMetrics(sim::Task task, const sim::EpisodeResult& result);

/// Issues as JSON: [{"sample": I, "what": TEXT}, ...], the one shape of an issue everywhere.
JsonArray IssuesJson(const std::vector<sim::EpisodeIssue>& issues);

/// A column's value over the executed scenes' results: a number, or text for kFirstText. The
/// mean of no scenes is NaN.
std::variant<double, std::string> AggregateColumn(
    const EpisodeMetric& metric, const std::vector<const sim::EpisodeResult*>& results);

/// A JSON number, count or Boolean as a double (true 1, false 0, null NaN).
double NumberOf(const JsonValue& value);

/// The table as Markdown: docs/episode_metrics.md is this text (a test compares them).
std::string EpisodeMetricsMarkdown();

}  // namespace ltldmp::experiments
