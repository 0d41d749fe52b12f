// How the results folder scales with the size of a sweep: merging N run records into
// results.csv and table.md (what `ltldmp run --merge-only` and the end of every shard do),
// for N = 10,000 and 100,000 synthetic records of a 10-setting, 8-metric kind, with table.md
// grouped into 20 rows and with one row per run (the default grouping when seed is in the grid).
//   build/tests/benchmarks/merge_benchmark
// Reports the time per merge, its complexity fit (should be O(N)), and the heap the merged
// results hold (`merged_MiB`, from mallinfo2). The records are written once per N before
// timing (into a temporary folder that is removed afterwards), so only the merge is timed and
// the page cache is warm, as it is on a node that just finished its shard.

#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/csv.h"
#include "experiments/runner/config.h"
#include "experiments/runner/experiment_kind.h"
#include "experiments/runner/grid.h"
#include "experiments/runner/result_store.h"
#include "experiments/runner/table.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;

constexpr int kGroups = 10;  // values of `group`, so table.md has 10 rows per 'variant'

ExperimentKind SyntheticKind() {
  ExperimentKind kind;
  kind.name = "synthetic";
  kind.help = "records only (merge benchmark)";
  kind.settings = {{"group", SettingType::kInt, "0", "table row", {}},
                   {"variant", SettingType::kString, "a", "second grouping", {"a", "b"}},
                   {"seed", SettingType::kInt, "0", "repetition", {}}};
  for (int i = 0; i < 7; ++i) {
    kind.settings.push_back({"fixed" + std::to_string(i), SettingType::kDouble, "0.5", "", {}});
  }
  for (int i = 0; i < 8; ++i) kind.metrics.push_back("metric" + std::to_string(i));
  kind.run = [](const Settings&, const RunContext&) { return RunOutput{}; };
  return kind;
}

// One sweep of `runs` records on disk, made once per size.
struct Sweep {
  std::vector<ExperimentKind> kinds = {SyntheticKind()};
  std::string yaml;
  ExperimentConfig config;
  std::vector<RunSpec> runs;
  fs::path dir;

  explicit Sweep(int runs_count) {
    const int seeds = runs_count / (2 * kGroups);
    yaml = "name: merge_benchmark\nkind: synthetic\ngrid:\n  group: {from: 0, count: " +
           std::to_string(kGroups) +
           "}\n  variant: [a, b]\n  seed: {from: 0, count: " + std::to_string(seeds) +
           "}\ntable:\n  group_by: [group, variant]\n";
    config = ParseExperimentConfig(yaml, "merge_benchmark.yaml", kinds);
    runs = ExpandGrid(config);
    dir = fs::temp_directory_path() / ("ltldmp_merge_benchmark_" + std::to_string(runs_count));
    fs::remove_all(dir);
    // The bytes ResultStore::Write writes, without its fsync per file (which would make the
    // set-up of 100,000 records take many minutes and is not what is measured).
    const ResultStore store(dir);
    fs::create_directories(dir / "runs");
    for (const RunSpec& run : runs) {
      RunOutput output;
      for (int m = 0; m < 8; ++m) {
        char value[32];
        std::snprintf(value, sizeof(value), "%.17g", 0.001 * run.index + m);
        output.metrics.emplace_back("metric" + std::to_string(m), value);
      }
      const RunRecord record = MakeRunRecord(run, output, 1.25);
      std::ofstream(store.RunFile(run), std::ios::binary)
          << base::FormatCsvRow(record.columns) << base::FormatCsvRow(record.values);
    }
  }
  ~Sweep() { fs::remove_all(dir); }
};

Sweep& SweepOf(int runs_count) {
  static std::map<int, std::unique_ptr<Sweep>> sweeps;
  std::unique_ptr<Sweep>& sweep = sweeps[runs_count];
  if (!sweep) sweep = std::make_unique<Sweep>(runs_count);
  return *sweep;
}

// Merges the sweep of state.range(0) records; `config` decides table.md's groups.
void Merge(benchmark::State& state, const Sweep& sweep, const ExperimentConfig& config) {
  const ResultStore store(sweep.dir);
  size_t held = 0;
  for (auto _ : state) {
    const size_t before = mallinfo2().uordblks;
    const MergedResults merged = store.Merge(sweep.runs);
    held = mallinfo2().uordblks - before;
    store.WriteResultsCsv(merged);
    const std::string table = FormatTable(config, merged);
    benchmark::DoNotOptimize(table.data());
    if (merged.runs.size() != sweep.runs.size()) state.SkipWithError("records missing");
  }
  state.SetComplexityN(state.range(0));
  state.counters["records"] = static_cast<double>(sweep.runs.size());
  state.counters["merged_MiB"] = static_cast<double>(held) / (1024.0 * 1024.0);
}
// table.md grouped by two settings: 20 rows.
void BM_MergeResultsFolder(benchmark::State& state) {
  const Sweep& sweep = SweepOf(static_cast<int>(state.range(0)));
  Merge(state, sweep, sweep.config);
}
BENCHMARK(BM_MergeResultsFolder)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Complexity(benchmark::oN);

// Without a table section table.md groups by every grid setting, seed included: one row per
// run, the case a linear search for a row's group would make quadratic.
void BM_MergeOneGroupPerRun(benchmark::State& state) {
  Sweep& sweep = SweepOf(static_cast<int>(state.range(0)));
  std::string yaml = sweep.yaml.substr(0, sweep.yaml.find("table:"));
  const ExperimentConfig config = ParseExperimentConfig(yaml, "merge_benchmark.yaml", sweep.kinds);
  Merge(state, sweep, config);
}
BENCHMARK(BM_MergeOneGroupPerRun)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Complexity(benchmark::oN);

void BM_ExpandGrid(benchmark::State& state) {
  Sweep& sweep = SweepOf(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ExpandGrid(sweep.config).size());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ExpandGrid)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Complexity(benchmark::oN);

}  // namespace
}  // namespace ltldmp::experiments::runner

BENCHMARK_MAIN();
