#include "experiments/runner/default_jobs.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace ltldmp::experiments::runner {
namespace {

// DefaultJobs with the given variables set and the others unset.
int JobsWith(const std::map<std::string, std::string>& variables, int usable_cores) {
  return DefaultJobs(
      [&](const char* name) -> const char* {
        const auto found = variables.find(name);
        return found == variables.end() ? nullptr : found->second.c_str();
      },
      usable_cores);
}

TEST(DefaultJobsTest, OutsideSlurmTheUsableCores) {
  EXPECT_EQ(JobsWith({}, 8), 8);
  // Without SLURM_JOB_ID the process is not in a job: a leftover variable in a login shell
  // (SLURM_CPUS_PER_TASK is also an input of srun) must not shrink a local run.
  EXPECT_EQ(JobsWith({{"SLURM_CPUS_PER_TASK", "2"}}, 8), 8);
  EXPECT_EQ(JobsWith({}, 0), 1);
}

TEST(DefaultJobsTest, InAJobTheCpusPerTask) {
  EXPECT_EQ(
      JobsWith(
          {{"SLURM_JOB_ID", "7"}, {"SLURM_CPUS_PER_TASK", "4"}, {"SLURM_JOB_CPUS_PER_NODE", "16"}},
          64),
      4);
}

TEST(DefaultJobsTest, WithoutCpusPerTaskTheJobsCpusOnThisNode) {
  EXPECT_EQ(JobsWith({{"SLURM_JOB_ID", "7"}, {"SLURM_JOB_CPUS_PER_NODE", "3"}}, 64), 3);
  // Several nodes with the same count: "N(xM)".
  EXPECT_EQ(JobsWith({{"SLURM_JOB_ID", "7"}, {"SLURM_JOB_CPUS_PER_NODE", "12(x2)"}}, 64), 12);
  // A malformed SLURM_CPUS_PER_TASK is not half read; the node's count is used.
  EXPECT_EQ(
      JobsWith(
          {{"SLURM_JOB_ID", "7"}, {"SLURM_CPUS_PER_TASK", "4x"}, {"SLURM_JOB_CPUS_PER_NODE", "6"}},
          64),
      6);
  EXPECT_EQ(
      JobsWith(
          {{"SLURM_JOB_ID", "7"}, {"SLURM_CPUS_PER_TASK", "0"}, {"SLURM_JOB_CPUS_PER_NODE", "6"}},
          64),
      6);
}

TEST(DefaultJobsTest, NeverMoreThanTheUsableCores) {
  // A job bound to 2 cores (task/affinity or cgroups) that claims 8.
  EXPECT_EQ(JobsWith({{"SLURM_JOB_ID", "7"}, {"SLURM_CPUS_PER_TASK", "8"}}, 2), 2);
}

TEST(DefaultJobsTest, InAJobWithoutCountsTheUsableCores) {
  EXPECT_EQ(JobsWith({{"SLURM_JOB_ID", "7"}}, 5), 5);
  EXPECT_EQ(JobsWith({{"SLURM_JOB_ID", "7"}, {"SLURM_JOB_CPUS_PER_NODE", "none"}}, 5), 5);
}

TEST(DefaultJobsTest, UsableCoresIsPositive) { EXPECT_GE(UsableCores(), 1); }

}  // namespace
}  // namespace ltldmp::experiments::runner
