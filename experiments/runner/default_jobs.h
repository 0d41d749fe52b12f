#pragma once
// How many runs `ltldmp run` starts at a time when --jobs is not given: the cores the process
// may use. Inside a Slurm job that is the job's allocation, which Slurm states in variables;
// the process's CPU affinity only shows it when the cluster binds tasks to cores (task/affinity
// or cgroups), and without that binding every core of the node would be counted, so two array
// tasks on one node would oversubscribe it.

#include <functional>

namespace ltldmp::experiments::runner {

// The cores this process may run on (sched_getaffinity; hardware_concurrency() if that fails;
// at least 1).
int UsableCores();

// The default of --jobs. Inside a Slurm job (SLURM_JOB_ID set): SLURM_CPUS_PER_TASK when it is
// a positive integer (set by --cpus-per-task), else the leading number of
// SLURM_JOB_CPUS_PER_NODE (e.g. "4" or "4(x2)": the CPUs of this node in the job), never more
// than `usable_cores`. Elsewhere, or when neither variable is usable: `usable_cores`.
// `environment` looks a variable up (std::getenv in the program, a map in tests) and returns
// nullptr when it is unset.
int DefaultJobs(const std::function<const char*(const char*)>& environment, int usable_cores);

}  // namespace ltldmp::experiments::runner
