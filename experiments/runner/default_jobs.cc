#include "experiments/runner/default_jobs.h"

#include <sched.h>

#include <algorithm>
#include <string>
#include <thread>

namespace ltldmp::experiments::runner {
namespace {

// The positive integer at the start of `text` ("4(x2)" -> 4), or 0 when there is none.
int LeadingPositive(const char* text) {
  if (text == nullptr) return 0;
  long long value = 0;
  int digits = 0;
  for (const char* c = text; *c >= '0' && *c <= '9' && digits < 9; ++c, ++digits) {
    value = value * 10 + (*c - '0');
  }
  return digits == 0 ? 0 : static_cast<int>(value);
}

}  // namespace

int UsableCores() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) == 0 && CPU_COUNT(&allowed) > 0) {
    return CPU_COUNT(&allowed);
  }
  const unsigned cores = std::thread::hardware_concurrency();  // 0 when unknown
  return cores == 0 ? 1 : static_cast<int>(cores);
}

int DefaultJobs(const std::function<const char*(const char*)>& environment, int usable_cores) {
  const int usable = std::max(1, usable_cores);
  if (environment("SLURM_JOB_ID") == nullptr) return usable;
  // SLURM_CPUS_PER_TASK must be the whole text ("4"); a malformed value falls back to the
  // node's count instead of being half read.
  const char* per_task = environment("SLURM_CPUS_PER_TASK");
  int allocated = 0;
  if (per_task != nullptr && std::to_string(LeadingPositive(per_task)) == per_task) {
    allocated = LeadingPositive(per_task);
  }
  if (allocated < 1) allocated = LeadingPositive(environment("SLURM_JOB_CPUS_PER_NODE"));
  if (allocated < 1) return usable;
  return std::min(allocated, usable);
}

}  // namespace ltldmp::experiments::runner
