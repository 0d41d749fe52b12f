// The command lines of experiments/examples/README.md, run on the committed example traces:
// each must give the verdict the README states.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "experiments/trace_csv.h"
#include "tests/experiments/run_cli.h"

namespace ltldmp::experiments {
namespace {

using test::CliResult;
using test::RunCli;

const std::filesystem::path kExamples = LTLDMP_EXAMPLES_DIR;

constexpr char kAvoid[] = "G(norm(p - o2)^2 >= 0.1)";
constexpr char kPatrol[] = "F(p == o2) & F(p == o3)";
constexpr char kSteady[] = "G(p[1] >= 0.25 & p[1] <= 0.75)";
constexpr char kSlow[] = "G(norm(d(p)) <= 0.015)";

struct Outcome {
  double loss = NAN;
  double exact_loss = NAN;
  bool satisfied = false;
};

Outcome CheckExample(const std::string& formula, const std::string& file,
                     const std::vector<std::string>& lets = {}) {
  std::vector<std::string> args = {
      "check", "--formula", formula, "--trace", (kExamples / file).string(), "--json"};
  for (const std::string& let : lets) {
    args.push_back("--let");
    args.push_back(let);
  }
  const CliResult result = RunCli(args);
  EXPECT_EQ(result.exit_code, kExitSuccess) << result.err;
  std::smatch match;
  const std::regex shape(R"(^\{"loss":([^,]+),"exact_loss":([^,]+),"satisfied":(true|false)\}\n$)");
  Outcome outcome;
  if (!std::regex_match(result.out, match, shape)) {
    ADD_FAILURE() << "unexpected output '" << result.out << "'";
    return outcome;
  }
  outcome.loss = std::stod(match[1]);
  outcome.exact_loss = std::stod(match[2]);
  outcome.satisfied = match[3] == "true";
  return outcome;
}

TEST(Examples, EveryTraceIsA2dCurveFrom00To11With100Samples) {
  for (const char* file : {"avoid_demo.csv", "avoid_detour.csv", "patrol_demo.csv",
                           "steady_demo.csv", "slow_demo.csv"}) {
    const TraceData data = ReadTraceCsv(kExamples / file);
    ASSERT_EQ(data.signature.signals().size(), 1u) << file;
    EXPECT_EQ(data.signature.signals()[0].name, "p") << file;
    EXPECT_EQ(data.signature.signals()[0].dim, 2) << file;
    ASSERT_EQ(data.trace.length(), 100) << file;
    const auto& p = data.trace.signals[0];
    EXPECT_EQ(p(0, 0), 0) << file;
    EXPECT_EQ(p(99, 0), 1) << file;
    EXPECT_NEAR(p(0, 1), file == std::string("steady_demo.csv") ? 0.5 : 0.0, 1e-6) << file;
  }
}

TEST(Examples, AvoidDemoPassesTooCloseToTheObject) {
  const Outcome outcome = CheckExample(kAvoid, "avoid_demo.csv", {"o2=0.5,0.5"});
  EXPECT_FALSE(outcome.satisfied);
  // The closest sample is (0.424242, 0.570014), squared distance 0.01064123476 (README).
  EXPECT_NEAR(outcome.exact_loss, 0.1 - 0.01064123476, 1e-12);
}

TEST(Examples, AvoidDetourKeepsItsDistance) {
  const Outcome outcome = CheckExample(kAvoid, "avoid_detour.csv", {"o2=0.5,0.5"});
  EXPECT_TRUE(outcome.satisfied);
  EXPECT_EQ(outcome.exact_loss, 0);
}

TEST(Examples, PatrolDemoVisitsBothObjects) {
  const Outcome outcome =
      CheckExample(kPatrol, "patrol_demo.csv", {"o2=0.252525,0.552487", "o3=0.747475,0.447513"});
  EXPECT_TRUE(outcome.satisfied);
  EXPECT_EQ(outcome.exact_loss, 0);
  // The mean soft min over T = 100 samples cannot go below about gamma * ln(T) = 0.023: the
  // paper's 0.0228 "patrol" figure.
  EXPECT_NEAR(outcome.loss, 0.005 * std::log(100.0), 1e-3);
}

TEST(Examples, SteadyDemoStaysInTheBand) {
  EXPECT_TRUE(CheckExample(kSteady, "steady_demo.csv").satisfied);
  const Outcome straight = CheckExample(kSteady, "slow_demo.csv");
  EXPECT_FALSE(straight.satisfied);
  EXPECT_NEAR(straight.exact_loss, 0.25, 1e-12);  // starts at y = 0 and ends at y = 1
}

TEST(Examples, SlowDemoTakesSmallSteps) {
  EXPECT_TRUE(CheckExample(kSlow, "slow_demo.csv").satisfied);
  const Outcome fast = CheckExample(kSlow, "avoid_demo.csv");
  EXPECT_FALSE(fast.satisfied);
  EXPECT_NEAR(fast.exact_loss, 0.017968 - 0.015, 1e-6);  // largest step minus the limit
}

TEST(Examples, ScalarDemoIsTheHandComputedCase) {
  const Outcome outcome = CheckExample("G(p <= 1)", "scalar_demo.csv");
  EXPECT_FALSE(outcome.satisfied);
  EXPECT_EQ(outcome.exact_loss, 0.5);
}

}  // namespace
}  // namespace ltldmp::experiments
