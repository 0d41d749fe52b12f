#include "experiments/check_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "base/format_number.h"
#include "experiments/trace_csv.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/experiments/run_cli.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

using test::CliResult;
using test::RunCli;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;
using ::testing::StartsWith;

// A JSON number as the JSON grammar defines it.
constexpr char kJsonNumber[] = R"(-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)";

struct JsonResult {
  double loss = 0;
  double exact_loss = 0;
  bool satisfied = false;
};

// Parses the --json line, failing the test unless it has exactly the documented shape.
JsonResult ParseJsonLine(const std::string& text) {
  const std::regex shape(std::string(R"(^\{"loss":()") + kJsonNumber + R"(),"exact_loss":()" +
                         kJsonNumber + R"(),"satisfied":(true|false)\}\n$)");
  std::smatch match;
  JsonResult result;
  if (!std::regex_match(text, match, shape)) {
    ADD_FAILURE() << "not the documented JSON line: '" << text << "'";
    return result;
  }
  result.loss = std::strtod(match[1].str().c_str(), nullptr);
  result.exact_loss = std::strtod(match[2].str().c_str(), nullptr);
  result.satisfied = match[3] == "true";
  return result;
}

class CheckCommandTest : public ::testing::Test {
 protected:
  // Writes a trace fixture and returns its path.
  std::string Trace(const std::string& content) {
    return scratch_.Write("trace" + std::to_string(count_++) + ".csv", content).string();
  }
  // `ltldmp check --formula formula --trace trace extra...`
  CliResult Check(const std::string& formula, const std::string& trace,
                  const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"check", "--formula", formula, "--trace", trace};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  }
  // The scalar trace p = [0.5, 1.5, 1.2].
  std::string ScalarTrace() { return Trace("p\n0.5\n1.5\n1.2\n"); }

 private:
  ::ltldmp::test::ScratchDir scratch_;
  int count_ = 0;
};

// ------------------------------------------------------------------------------------------
// Good paths
// ------------------------------------------------------------------------------------------

TEST_F(CheckCommandTest, JsonOutputIsOneObjectWithExactKeysThatRoundTrips) {
  const std::string trace = Trace("p.0,p.1\n0,0.1\n0.3,0.45\n0.7,0.8\n1,0.9\n");
  const std::string formula = "G(p[1] >= 0.25 & p[1] <= 0.75)";
  const CliResult result = Check(formula, trace, {"--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_EQ(result.err, "");
  const JsonResult json = ParseJsonLine(result.out);

  // The printed numbers read back as exactly what the library computes.
  const TraceData data = ReadTraceCsv(trace);
  learn::ltl::Evaluator evaluator(learn::ltl::CompiledFormula::Compile(formula, data.signature));
  const learn::ltl::Evaluation expected = evaluator.Evaluate(data.trace, {}, 0);
  EXPECT_EQ(json.loss, expected.loss);
  EXPECT_EQ(json.exact_loss, expected.exact_loss);
  EXPECT_EQ(json.satisfied, expected.satisfied);
  EXPECT_FALSE(json.satisfied);
  EXPECT_NEAR(json.exact_loss, 0.15, 1e-12);  // max(0.25 - 0.1, 0.9 - 0.75)
}

TEST_F(CheckCommandTest, FormatsJsonWithTheShortestExactNumbersAndNullForNonFinite) {
  EXPECT_EQ(FormatEvaluationJson({0.1, 0, true}),
            R"({"loss":0.1,"exact_loss":0,"satisfied":true})");
  EXPECT_EQ(FormatEvaluationJson({1e-5, 12345.5, false}),
            R"({"loss":1e-05,"exact_loss":12345.5,"satisfied":false})");
  EXPECT_EQ(FormatEvaluationJson({-1e300, 1.0 / 3, false}),
            R"({"loss":-1e+300,"exact_loss":0.3333333333333333,"satisfied":false})");
  EXPECT_EQ(FormatEvaluationJson({std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::quiet_NaN(), false}),
            R"({"loss":null,"exact_loss":null,"satisfied":false})");
}

TEST_F(CheckCommandTest, SatisfiedSteadySpecReportsZeroExactLoss) {
  const std::string trace = Trace("p.0,p.1\n0,0.25\n0.5,0.5\n1,0.75\n");
  const CliResult result = Check("G(p[1] >= 0.25 & p[1] <= 0.75)", trace, {"--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  const JsonResult json = ParseJsonLine(result.out);
  EXPECT_EQ(json.exact_loss, 0);
  EXPECT_TRUE(json.satisfied);
  EXPECT_THAT(result.out, HasSubstr(R"("exact_loss":0,"satisfied":true})"));
}

TEST_F(CheckCommandTest, ViolatedSpecReportsHandComputedExactLoss) {
  // G(p <= 1) on [0.5, 1.5, 1.2]: the worst violation is 1.5 - 1 = 0.5.
  const CliResult result = Check("G(p <= 1)", ScalarTrace(), {"--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  const JsonResult json = ParseJsonLine(result.out);
  EXPECT_EQ(json.exact_loss, 0.5);
  EXPECT_FALSE(json.satisfied);
  // Soft max over T = 3 with gamma 0.005, mean: close to the exact value, below it.
  EXPECT_NEAR(json.loss, 0.5, 0.005 * std::log(3.0) + 1e-12);
}

TEST_F(CheckCommandTest, AtShiftsTheEvaluationIndex) {
  const std::string trace = ScalarTrace();
  EXPECT_EQ(ParseJsonLine(Check("p <= 1", trace, {"--json"}).out).exact_loss, 0);
  EXPECT_EQ(ParseJsonLine(Check("p <= 1", trace, {"--json", "--at", "1"}).out).exact_loss, 0.5);
  const JsonResult last = ParseJsonLine(Check("G(p <= 1)", trace, {"--json", "--at", "2"}).out);
  EXPECT_NEAR(last.exact_loss, 0.2, 1e-12);  // only 1.2 is left
  EXPECT_FALSE(last.satisfied);
  EXPECT_TRUE(ParseJsonLine(Check("X(p > 1)", trace, {"--json", "--at", "0"}).out).satisfied);
  EXPECT_FALSE(ParseJsonLine(Check("X(p > 1)", trace, {"--json", "--at", "2"}).out).satisfied);
}

TEST_F(CheckCommandTest, LetConstantsReachTheFormula) {
  const std::string trace = Trace("p.0,p.1\n0,0\n0.5,0.5\n1,1\n");
  // Passing through o2: the squared distance 0 misses 0.1 by exactly 0.1.
  const CliResult hit = Check("G(norm(p - o2)^2 >= 0.1)", trace, {"--let", "o2=0.5,0.5", "--json"});
  ASSERT_EQ(hit.exit_code, kExitSuccess) << hit.err;
  EXPECT_NEAR(ParseJsonLine(hit.out).exact_loss, 0.1, 1e-15);
  const CliResult two =
      Check("F(p == o2) & F(p == o3)", trace, {"--let", "o2=0.5,0.5", "--let", "o3=1,1", "--json"});
  ASSERT_EQ(two.exit_code, kExitSuccess) << two.err;
  EXPECT_TRUE(ParseJsonLine(two.out).satisfied);
  EXPECT_EQ(ParseJsonLine(two.out).exact_loss, 0);
}

TEST_F(CheckCommandTest, OptionsChangeTheSoftLoss) {
  const std::string trace = ScalarTrace();
  const JsonResult exact = ParseJsonLine(Check("G(p <= 1)", trace, {"--json", "--gamma", "0"}).out);
  EXPECT_EQ(exact.loss, 0.5);  // gamma 0 is the exact max
  const JsonResult sum =
      ParseJsonLine(Check("G(p <= 1)", trace, {"--json", "--soft", "sum", "--gamma", "0.1"}).out);
  const JsonResult mean =
      ParseJsonLine(Check("G(p <= 1)", trace, {"--json", "--soft", "mean", "--gamma", "0.1"}).out);
  EXPECT_NEAR(sum.loss - mean.loss, 0.1 * std::log(3.0), 1e-12);  // ln n apart
  const JsonResult false_loss =
      ParseJsonLine(Check("false", trace, {"--json", "--false-loss", "3"}).out);
  EXPECT_EQ(false_loss.exact_loss, 3);
  const JsonResult zeta = ParseJsonLine(Check("p != 0.5", trace, {"--json", "--zeta", "2"}).out);
  EXPECT_EQ(zeta.exact_loss, 2);
}

TEST_F(CheckCommandTest, TextOutputEchoesFormulaNnfTraceOptionsAndResults) {
  const std::string trace = ScalarTrace();
  const CliResult result =
      Check("!G(p <= 1)", trace,
            {"--soft", "sum", "--gamma", "0.01", "--zeta", "2", "--false-loss", "3", "--at", "1"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_THAT(result.out, HasSubstr("formula     !G(p <= 1)\n"));
  EXPECT_THAT(result.out, MatchesRegex("(.|\n)*nnf         F[^!\n]*p > 1[^!\n]*\n(.|\n)*"));
  EXPECT_THAT(result.out, HasSubstr("trace       " + trace + ": T = 3 samples; signals p (1-D)\n"));
  EXPECT_THAT(result.out, HasSubstr("constants   none\n"));
  EXPECT_THAT(result.out,
              HasSubstr("options     at 1, gamma 0.01, soft sum, zeta 2, false-loss 3\n"));
  EXPECT_THAT(result.out, HasSubstr("exact loss  0\n"));
  EXPECT_THAT(result.out, HasSubstr("verdict     satisfied\n"));
  EXPECT_THAT(result.out, HasSubstr("soft loss   "));
}

TEST_F(CheckCommandTest, TextOutputShowsDefaultsAndConstants) {
  const std::string trace = Trace("p.0,p.1\n0,0\n");
  const CliResult result = Check("p == o", trace, {"--let", "o=0.5,0.25"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, HasSubstr("signals p (2-D)\n"));
  EXPECT_THAT(result.out, HasSubstr("constants   o = [0.5, 0.25]\n"));
  EXPECT_THAT(result.out,
              HasSubstr("options     at 0, gamma 0.005, soft mean, zeta 1, false-loss 1\n"));
  EXPECT_THAT(result.out, HasSubstr("verdict     violated\n"));
}

TEST_F(CheckCommandTest, RunCheckTakesArgumentsDirectly) {
  CheckArgs args;
  args.formula = "G(p <= 1)";
  args.trace_path = ScalarTrace();
  args.json = true;
  std::ostringstream out, err;
  EXPECT_EQ(RunCheck(args, out, err), kExitSuccess) << err.str();
  EXPECT_EQ(ParseJsonLine(out.str()).exact_loss, 0.5);
}

// ------------------------------------------------------------------------------------------
// Bad input: exit code 1, "error: <message>" on stderr, nothing on stdout
// ------------------------------------------------------------------------------------------

TEST_F(CheckCommandTest, AtOutsideTheTraceIsAnInputError) {
  const std::string trace = ScalarTrace();
  for (const std::string at : {"3", "-1", "100"}) {
    const CliResult result = Check("G(p <= 1)", trace, {"--at", at});
    EXPECT_EQ(result.exit_code, kExitInputError) << at;
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err, "error: --at " + at +
                              " is outside the trace: expected 0 <= at < T = 3 "
                              "(the number of samples in " +
                              trace + "), got " + at + "\n");
  }
}

TEST_F(CheckCommandTest, MalformedCsvNamesRowAndColumn) {
  const std::string trace = Trace("p.0,p.1\n0,0\n0,zero\n");
  const CliResult result = Check("G(p[0] <= 1)", trace);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err,
            "error: " + trace + ":3: column 2 ('p.1'): expected a number, got 'zero'\n");
}

TEST_F(CheckCommandTest, EmptyTraceIsAnInputError) {
  const std::string trace = Trace("p.0,p.1\n");
  const CliResult result = Check("true", trace);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.err, "error: " + trace +
                            ": empty trace: expected at least one data row after the header, "
                            "got none\n");
}

TEST_F(CheckCommandTest, NanOrInfInTheTraceIsAnInputError) {
  const std::string nan_trace = Trace("p\n0\nnan\n");
  const CliResult nan = Check("G(p <= 1)", nan_trace);
  EXPECT_EQ(nan.exit_code, kExitInputError);
  EXPECT_EQ(nan.err, "error: " + nan_trace +
                         ":3: column 1 ('p'): expected a finite number (no NaN or Inf), got "
                         "'nan'\n");
  const std::string inf_trace = Trace("q,p\n-inf,0\n");
  const CliResult inf = Check("G(p <= 1)", inf_trace);
  EXPECT_EQ(inf.exit_code, kExitInputError);
  EXPECT_THAT(inf.err, HasSubstr(":2: column 1 ('q'): expected a finite number (no NaN or "
                                 "Inf), got '-inf'"));
}

TEST_F(CheckCommandTest, MissingTraceFileIsAnInputError) {
  const CliResult result = Check("true", "/nonexistent/dir/trace.csv");
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.err,
            "error: cannot read trace file '/nonexistent/dir/trace.csv': No such file or "
            "directory\n");
}

// A formula error ends with the formula and a caret under column `column` (1-based).
void ExpectCaretAt(const std::string& err, const std::string& formula, int column) {
  EXPECT_THAT(err, HasSubstr("column " + std::to_string(column) + ":"));
  const std::string pointer = "\n  " + formula + "\n  " + std::string(column - 1, ' ') + "^";
  EXPECT_THAT(err, HasSubstr(pointer)) << "expected the caret under column " << column;
}

TEST_F(CheckCommandTest, SyntaxErrorShowsColumnAndCaret) {
  const CliResult result = Check("G(p <= 1", ScalarTrace());
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.out, "");
  EXPECT_THAT(result.err, StartsWith("error: column 9: expected ')'"));
  ExpectCaretAt(result.err, "G(p <= 1", 9);
  const CliResult junk = Check("G(p <= 1) )", ScalarTrace());
  EXPECT_EQ(junk.exit_code, kExitInputError);
  ExpectCaretAt(junk.err, "G(p <= 1) )", 11);
}

TEST_F(CheckCommandTest, UnknownSignalIsAnInputError) {
  const CliResult result = Check("G(q <= 1)", ScalarTrace());
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, AllOf(StartsWith("error: column 3:"), HasSubstr("unknown name 'q'")));
  ExpectCaretAt(result.err, "G(q <= 1)", 3);
}

TEST_F(CheckCommandTest, LetConstantIsKnownToTheFormulaOnlyWhenGiven) {
  const std::string trace = Trace("p.0,p.1\n0,0\n");
  const CliResult result = Check("G(dist(p, o2) >= 0.1)", trace);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("unknown name 'o2'"));
  ExpectCaretAt(result.err, "G(dist(p, o2) >= 0.1)", 11);
}

TEST_F(CheckCommandTest, DimensionMismatchIsAnInputError) {
  const std::string trace = Trace("p.0,p.1\n0,0\n1,1\n");
  const CliResult result = Check("p <= [1,2,3]", trace);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.out, "");
  EXPECT_THAT(result.err, AllOf(StartsWith("error: column "), HasSubstr("dimension"),
                                HasSubstr("2-D"), HasSubstr("3-D")));
  EXPECT_THAT(result.err, HasSubstr("\n  p <= [1,2,3]\n"));
  EXPECT_THAT(result.err, MatchesRegex("(.|\n)*\n +\\^\n?$"));
}

TEST_F(CheckCommandTest, LetNameOfASignalIsAnInputError) {
  const std::string trace = ScalarTrace();
  const CliResult result = Check("true", trace, {"--let", "p=1"});
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.err,
            "error: --let p: expected a name that is not a signal of the trace, "
            "got 'p', a signal (column) of " +
                trace + "\n");
}

// p = [0.5, 1.5, 1.2] and G(p <= 1.25) fails at sample 1 by 0.25: every signed semantics says
// so with its own number, the verdict and the exact loss are the loss semantics'.
TEST_F(CheckCommandTest, SignedSemanticsPrintRobustnessVerdictAndHingeLoss) {
  const std::string trace = ScalarTrace();
  const CliResult classical =
      Check("G(p <= 1.25)", trace, {"--semantics", "classical", "--margin", "0.25"});
  ASSERT_EQ(classical.exit_code, kExitSuccess) << classical.err;
  EXPECT_THAT(classical.out, HasSubstr(", margin 0.25, semantics classical\n"));
  EXPECT_THAT(classical.out, HasSubstr("robustness  -0.25\n"));
  EXPECT_THAT(classical.out, HasSubstr("hinge loss  0.5\n"));
  EXPECT_THAT(classical.out, HasSubstr("verdict     violated\n"));

  const CliResult agm = Check("G(p <= 1.25)", trace, {"--semantics", "agm", "--agm-scale", "2"});
  ASSERT_EQ(agm.exit_code, kExitSuccess) << agm.err;
  // AGM: mean of the negative parts of (0.75, -0.25, 0.05) / 2 over three samples.
  EXPECT_THAT(agm.out, HasSubstr("robustness  " + base::FormatShortest(-0.125 / 3) + "\n"));

  const CliResult json = Check("G(p <= 1.25)", trace, {"--semantics", "cumulative", "--json"});
  ASSERT_EQ(json.exit_code, kExitSuccess) << json.err;
  EXPECT_THAT(json.out, HasSubstr("\"robustness\":-0.25"));
  EXPECT_THAT(json.out, HasSubstr("\"robustness_positive\":0,\"robustness_negative\":-0.25"));
  // The loss semantics' JSON keeps exactly its three keys.
  const CliResult loss = Check("G(p <= 1.25)", trace, {"--json"});
  EXPECT_THAT(loss.out, Not(HasSubstr("robustness")));
}

TEST_F(CheckCommandTest, BadSemanticsOrParameterIsAUsageError) {
  const CliResult name = Check("true", ScalarTrace(), {"--semantics", "stl"});
  EXPECT_EQ(name.exit_code, kExitUsageError);
  EXPECT_THAT(name.err, AllOf(StartsWith("error: --semantics"),
                              HasSubstr("expected 'loss', 'classical', 'lse', 'agm', 'dgmsr' or "
                                        "'cumulative', got 'stl'")));
  const CliResult temperature = Check("true", ScalarTrace(), {"--temperature", "0"});
  EXPECT_EQ(temperature.exit_code, kExitUsageError);
  EXPECT_THAT(temperature.err, AllOf(StartsWith("error: --temperature: "),
                                     HasSubstr("expected a finite number > 0")));
  const CliResult p = Check("true", ScalarTrace(), {"--dgmsr-p", "0"});
  EXPECT_EQ(p.exit_code, kExitUsageError);
  EXPECT_THAT(p.err, AllOf(StartsWith("error: --dgmsr-p: "), HasSubstr("[1, 64], got 0")));
}

// ------------------------------------------------------------------------------------------
// Bad command line: exit code 2
// ------------------------------------------------------------------------------------------

TEST_F(CheckCommandTest, UnknownOptionIsAUsageError) {
  const CliResult result = Check("true", ScalarTrace(), {"--bogus", "1"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_EQ(result.out, "");
  EXPECT_THAT(result.err, AllOf(StartsWith("error: "), HasSubstr("--bogus"),
                                HasSubstr("Run 'ltldmp --help' for the usage.")));
}

TEST_F(CheckCommandTest, BadSoftValueIsAUsageError) {
  const CliResult result = Check("true", ScalarTrace(), {"--soft", "max"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err,
              AllOf(StartsWith("error: --soft"), HasSubstr("expected 'mean' or 'sum', got 'max'")));
}

TEST_F(CheckCommandTest, NegativeGammaIsAUsageError) {
  const CliResult result = Check("true", ScalarTrace(), {"--gamma", "-1"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_EQ(result.out, "");
  EXPECT_THAT(result.err, AllOf(StartsWith("error: --gamma: "), HasSubstr("gamma"),
                                HasSubstr("expected a finite number >= 0"), HasSubstr("-1")));
}

TEST_F(CheckCommandTest, NonPositiveZetaOrFalseLossIsAUsageError) {
  const CliResult zeta = Check("true", ScalarTrace(), {"--zeta", "0"});
  EXPECT_EQ(zeta.exit_code, kExitUsageError);
  EXPECT_THAT(zeta.err, AllOf(StartsWith("error: --zeta: "), HasSubstr("> 0")));
  const CliResult false_loss = Check("true", ScalarTrace(), {"--false-loss", "-2"});
  EXPECT_EQ(false_loss.exit_code, kExitUsageError);
  EXPECT_THAT(false_loss.err, AllOf(StartsWith("error: --false-loss: "), HasSubstr("> 0")));
  const CliResult nan_gamma = Check("true", ScalarTrace(), {"--gamma", "nan"});
  EXPECT_EQ(nan_gamma.exit_code, kExitUsageError);
  EXPECT_THAT(nan_gamma.err, AllOf(StartsWith("error: --gamma: "), HasSubstr("finite")));
}

TEST_F(CheckCommandTest, NonNumericOptionValueIsAUsageError) {
  const CliResult gamma = Check("true", ScalarTrace(), {"--gamma", "small"});
  EXPECT_EQ(gamma.exit_code, kExitUsageError);
  EXPECT_THAT(gamma.err, AllOf(StartsWith("error: "), HasSubstr("--gamma"), HasSubstr("small")));
  const CliResult at = Check("true", ScalarTrace(), {"--at", "1.5"});
  EXPECT_EQ(at.exit_code, kExitUsageError);
  EXPECT_THAT(at.err, AllOf(StartsWith("error: "), HasSubstr("--at"), HasSubstr("1.5")));
}

TEST_F(CheckCommandTest, BadLetIsAUsageError) {
  const CliResult result = Check("true", ScalarTrace(), {"--let", "o2"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_EQ(result.err,
            "error: --let 'o2': expected NAME=v1,v2,... (e.g. o2=0.5,0.5), got no '='\n");
  const CliResult nan = Check("true", ScalarTrace(), {"--let", "o2=0.5,nan"});
  EXPECT_EQ(nan.exit_code, kExitUsageError);
  EXPECT_THAT(nan.err, HasSubstr("value 2: expected a finite number (no NaN or Inf), got 'nan'"));
  const CliResult twice = Check("true", ScalarTrace(), {"--let", "o=1", "--let", "o=2"});
  EXPECT_EQ(twice.exit_code, kExitInputError);
  EXPECT_THAT(twice.err, HasSubstr("expected each constant name once, got 'o' twice"));
}

TEST_F(CheckCommandTest, MissingRequiredOptionIsAUsageError) {
  const CliResult result = RunCli({"check", "--trace", ScalarTrace()});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, AllOf(StartsWith("error: "), HasSubstr("--formula")));
  const CliResult no_value = RunCli({"check", "--formula", "true", "--trace"});
  EXPECT_EQ(no_value.exit_code, kExitUsageError);
  EXPECT_THAT(no_value.err, AllOf(StartsWith("error: "), HasSubstr("--trace")));
}

TEST_F(CheckCommandTest, OptionGivenTwiceOrStrayArgumentIsAUsageError) {
  const CliResult twice = Check("true", ScalarTrace(), {"--gamma", "0.1", "--gamma", "0.2"});
  EXPECT_EQ(twice.exit_code, kExitUsageError);
  EXPECT_THAT(twice.err, AllOf(StartsWith("error: "), HasSubstr("--gamma")));
  // --let takes one value per occurrence, so a second value is not silently taken as a let.
  const CliResult stray = Check("true", ScalarTrace(), {"--let", "a=1", "b=2"});
  EXPECT_EQ(stray.exit_code, kExitUsageError);
  EXPECT_THAT(stray.err, AllOf(StartsWith("error: "), HasSubstr("b=2")));
}

TEST_F(CheckCommandTest, HelpDescribesEveryOptionWithDefaultsAndAnExample) {
  const CliResult result = RunCli({"check", "--help"});
  EXPECT_EQ(result.exit_code, kExitSuccess);
  EXPECT_EQ(result.err, "");
  for (const std::string option : {"--formula", "--trace", "--let", "--gamma", "--soft", "--zeta",
                                   "--false-loss", "--at", "--json"}) {
    EXPECT_THAT(result.out, HasSubstr(option)) << option;
  }
  for (const std::string text : {"0.005", "mean", "sum", "REQUIRED", "Repeat", "shortest text",
                                 "ltldmp check --formula 'G(norm(p - o2)^2 >= 0.1)' --let "
                                 "o2=0.5,0.5",
                                 "Exit status"}) {
    EXPECT_THAT(result.out, HasSubstr(text)) << text;
  }
  EXPECT_THAT(result.out, Not(HasSubstr("error")));
}

}  // namespace
}  // namespace ltldmp::experiments
