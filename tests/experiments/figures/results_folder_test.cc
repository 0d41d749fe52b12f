#include "experiments/figures/results_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/runner/config_error.h"
#include "experiments/runner/grid.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments::figures {
namespace {

using ::testing::HasSubstr;
using runner::ConfigError;

TEST(ResultsFolder, SelectsOkRowsBySettingsAndFindsTheirFiles) {
  const ::ltldmp::test::ScratchDir dir;
  dir.Write("results.csv",
            "run,task,mode,seed,loss,seconds,status,failure\n"
            "\"task=avoid,mode=train,seed=0\",avoid,train,0,0.5,1,ok,\n"
            "\"task=avoid,mode=train,seed=1\",avoid,train,1,0.25,1,ok,\n"
            "\"task=avoid,mode=adversarial,seed=0\",avoid,adversarial,0,,1,failed,NaN\n");
  const ResultsFolder results(dir.path());
  EXPECT_EQ(results.Select({{"mode", "train"}}), (std::vector<int>{0, 1}));
  EXPECT_TRUE(results.Select({{"mode", "adversarial"}}).empty());  // failed rows are skipped
  EXPECT_EQ(results.Number(1, "loss"), 0.25);
  EXPECT_EQ(results.LogFile(0),
            dir.path() / "logs" / (runner::FileSafeName("task=avoid,mode=train,seed=0") + ".csv"));
  EXPECT_THAT([&] { results.Select({{"colour", "red"}}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("no column 'colour'")));
}

TEST(ResultsFolder, MissingResultsNameTheFile) {
  const ::ltldmp::test::ScratchDir dir;
  EXPECT_THAT([&] { ResultsFolder results(dir.path()); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("results.csv: cannot read")));
}

TEST(ReadCsvColumns, KeepsTheFilteredRowsInOrder) {
  const ::ltldmp::test::ScratchDir dir;
  const auto file = dir.Write("t.csv", "set,scene,x,y\ntrain,0,1,2\ntest,0,3,4\ntrain,0,5,6\n");
  const Eigen::MatrixXd values = ReadCsvColumns(file, {"y", "x"}, {{"set", "train"}});
  ASSERT_EQ(values.rows(), 2);
  EXPECT_EQ(values(0, 0), 2);
  EXPECT_EQ(values(1, 1), 5);
}

TEST(ReadCsvColumns, NonNumericValueNamesFileLineAndColumn) {
  const ::ltldmp::test::ScratchDir dir;
  const auto file = dir.Write("t.csv", "x,y\n1,2\n3,oops\n");
  EXPECT_THAT([&] { ReadCsvColumns(file, {"x", "y"}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("t.csv:3: column 'y': expected a "
                                                              "number, got 'oops'")));
  EXPECT_THAT([&] { ReadCsvColumns(file, {"z"}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("no column 'z'")));
}

}  // namespace
}  // namespace ltldmp::experiments::figures
