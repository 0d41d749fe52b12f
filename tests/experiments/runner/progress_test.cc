#include "experiments/runner/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace ltldmp::experiments::runner {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(ProgressReporter, NonTerminalPrintsOneLinePerFinishedRun) {
  std::ostringstream err;
  ProgressReporter progress(err, {}, 4, 1);
  progress.Started(1, "seed=2");
  progress.Progress(1, 0.5, "epoch 1/2");
  progress.Finished(1, "seed=2", RunStatus::kOk, "", 1.25);
  progress.Started(2, "seed=3");
  progress.Finished(2, "seed=3", RunStatus::kFailed, "loss nan\nat epoch 2", 0.04);
  progress.Close();
  EXPECT_EQ(err.str(),
            "[2/4] ok 1.2 s  seed=2\n"
            "[3/4] failed 0.0 s  seed=3: loss nan at epoch 2\n");
}

TEST(ProgressReporter, TerminalRedrawsOneLineAtMostTenTimesASecond) {
  std::ostringstream err;
  double now = 100;
  ProgressReporter::Options options;
  options.terminal = true;
  options.now = [&now] { return now; };
  ProgressReporter progress(err, options, 160, 11);
  progress.Started(11, "task=avoid,mode=train,seed=3");
  EXPECT_EQ(err.str(), "\r[11/160] 1 running, eta --:--  task=avoid,mode=train,seed=3\033[K");
  err.str("");
  for (int epoch = 1; epoch <= 50; ++epoch) {  // within 0.05 s: no redraw
    now += 0.001;
    progress.Progress(11, epoch / 200.0, "epoch " + std::to_string(epoch) + "/200");
  }
  EXPECT_EQ(err.str(), "");
  now += 0.1;
  progress.Started(12, "task=avoid,mode=train,seed=4");
  progress.Progress(11, 0.25, "epoch 50/200");
  EXPECT_EQ(err.str(),
            "\r[11/160] 2 running, eta --:--  task=avoid,mode=train,seed=3 (epoch 50/200)\033[K");
  err.str("");
  now += 0.5;
  progress.Finished(11, "task=avoid,mode=train,seed=3", RunStatus::kOk, "", 3);
  // 1 run finished in 0.65 s, 148 to go: eta 96 s.
  EXPECT_EQ(err.str(), "\r[12/160] 1 running, eta 01:36  task=avoid,mode=train,seed=4\033[K");
  err.str("");
  now += 0.01;
  progress.Finished(12, "task=avoid,mode=train,seed=4", RunStatus::kFailed, "diverged", 1);
  EXPECT_THAT(err.str(), HasSubstr("\r\033[K[13/160] failed 1.0 s  task=avoid,mode=train,seed=4: "
                                   "diverged\n"))
      << "a failure stays on screen even between redraws";
  err.str("");
  progress.Close();
  EXPECT_EQ(err.str(), "\r\033[K");
}

TEST(ProgressReporter, TerminalLineIsCutToTheWidth) {
  std::ostringstream err;
  ProgressReporter::Options options;
  options.terminal = true;
  options.width = 30;
  options.now = [] { return 0.0; };
  ProgressReporter progress(err, options, 9, 0);
  progress.Started(0, "task=avoid,mode=adversarial,seed=12345");
  EXPECT_EQ(err.str(), "\r[0/9] 1 running, eta --:--  t\033[K");
  EXPECT_THAT(err.str(), Not(HasSubstr("\n")));
}

TEST(ProgressReporter, FormatsDurations) {
  EXPECT_EQ(ProgressReporter::FormatDuration(41), "00:41");
  EXPECT_EQ(ProgressReporter::FormatDuration(61.4), "01:01");
  EXPECT_EQ(ProgressReporter::FormatDuration(3600 + 62), "1:01:02");
  EXPECT_EQ(ProgressReporter::FormatDuration(-5), "00:00");
}

}  // namespace
}  // namespace ltldmp::experiments::runner
