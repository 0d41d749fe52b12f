#pragma once
// Expands an experiment's grid into its runs: the cartesian product of the grid's value lists,
// in a fixed order (the first grid setting varies slowest, the last fastest, as nested loops
// written in file order), each run with every setting of the kind filled in (grid value, fixed
// value or default). The order is the order of results.csv and the index that --shard splits
// on, so it depends only on the experiment file.

#include <string>
#include <vector>

#include "experiments/runner/config.h"
#include "experiments/runner/settings.h"

namespace ltldmp::experiments::runner {

struct RunSpec {
  int index = 0;     // position in grid order, from 0
  std::string id;    // grid values, e.g. "task=avoid,mode=train,seed=3"; "single" without a grid
  std::string name;  // FileSafeName(id): the name of its files under runs/, logs/, files/
  Settings settings;
};

// All runs of `config`, in grid order. Calls the kind's `validate` on every run, so range errors
// surface before anything runs; throws ConfigError (with the run's id appended) for those.
std::vector<RunSpec> ExpandGrid(const ExperimentConfig& config);

// A file name for a run id: the id itself when it has only [A-Za-z0-9._,=+-] and is at most 120
// characters; otherwise the id with other characters replaced by '_', shortened, and a hash of
// the whole id appended, so different ids still get different names.
std::string FileSafeName(const std::string& id);

}  // namespace ltldmp::experiments::runner
