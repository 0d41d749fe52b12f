// Tests of learn/ltl/compile: the Signature, name binding and dimension errors (CompileError
// with a column and caret), CheckTrace (shapes, lengths, finite values) and the negation
// normal form (no negations left; same verdict and losses as the formula as written).

#include "learn/ltl/compile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/ltl/evaluate.h"
#include "learn/ltl/parser.h"
#include "learn/ltl/program.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::RandomFormulaGenerator;
using test_support::TestSignature;

std::vector<std::string> SplitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// Expects Compile(text) to throw a CompileError that points (column and caret, as ParseError)
// at one of `columns` (0-based) and whose message line contains every string of `needles`.
void ExpectCompileError(const std::string& text, const std::vector<int>& columns,
                        const std::vector<std::string>& needles,
                        const Signature& signature = TestSignature()) {
  SCOPED_TRACE("formula: " + text);
  try {
    CompiledFormula::Compile(text, signature);
    ADD_FAILURE() << "compiled without error";
  } catch (const CompileError& e) {
    const std::string what = e.what();
    // "column N: message", the text, a caret under column N - 1.
    const std::vector<std::string> lines = SplitLines(what);
    ASSERT_GE(lines.size(), 3u) << what;
    const std::string message = lines[0].substr(lines[0].find(':') + 1);
    for (const std::string& needle : needles) {
      EXPECT_NE(message.find(needle), std::string::npos)
          << "'" << needle << "' not in the message line:\n"
          << what;
    }
    int column = -1;
    ASSERT_EQ(std::sscanf(lines[0].c_str(), "column %d:", &column), 1) << what;
    --column;
    EXPECT_EQ(e.column(), column) << "column() agrees with the message";
    EXPECT_NE(lines[0].find(e.reason()), std::string::npos) << "reason() is the message line's";
    bool ok = false;
    for (int c : columns) ok = ok || c == column;
    EXPECT_TRUE(ok) << "points at 0-based column " << column << ":\n" << what;
    ASSERT_GE(lines[1].size(), text.size());
    const size_t prefix = lines[1].size() - text.size();
    EXPECT_EQ(lines[1].substr(prefix), text) << what;
    EXPECT_EQ(lines[2].find('^'), prefix + column) << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected CompileError, got: " << e.what();
  }
}

// ---- Signature -------------------------------------------------------------------------------

TEST(Signature, AddsSignalsAndConstantsAndFindsThem) {
  Signature s;
  EXPECT_EQ(s.AddSignal("p", 2), 0);
  EXPECT_EQ(s.AddSignal("q", 1), 1);
  EXPECT_EQ(s.AddConstant("o", 3), 0);
  EXPECT_EQ(s.FindSignal("q"), 1);
  EXPECT_EQ(s.FindConstant("o"), 0);
  EXPECT_FALSE(s.FindSignal("o").has_value());
  EXPECT_FALSE(s.FindConstant("p").has_value());
  EXPECT_FALSE(s.FindSignal("r").has_value());
  ASSERT_EQ(s.signals().size(), 2u);
  EXPECT_EQ(s.signals()[0].name, "p");
  EXPECT_EQ(s.signals()[0].dim, 2);
  EXPECT_EQ(s.constants()[0].dim, 3);
}

TEST(Signature, RejectsEmptyDuplicateAndZeroDimensionalEntries) {
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  EXPECT_THROW(s.AddSignal("", 1), base::InputError);
  EXPECT_THROW(s.AddSignal("p", 2), base::InputError);
  EXPECT_THROW(s.AddConstant("p", 2), base::InputError);  // one name space
  EXPECT_THROW(s.AddSignal("o", 1), base::InputError);
  EXPECT_THROW(s.AddSignal("r", 0), base::InputError);
  EXPECT_THROW(s.AddConstant("k", -1), base::InputError);
  try {
    s.AddSignal("p", 1);
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p"), std::string::npos) << e.what();
  }
}

TEST(Signature, ZeroTraceHasTheSignatureShape) {
  const Trace t = MakeZeroTrace(TestSignature(), 5);
  ASSERT_EQ(t.signals.size(), 2u);
  ASSERT_EQ(t.constants.size(), 2u);
  EXPECT_EQ(t.signals[0].rows(), 5);
  EXPECT_EQ(t.signals[0].cols(), 2);
  EXPECT_EQ(t.signals[1].cols(), 1);
  EXPECT_EQ(t.constants[0].size(), 2);
  EXPECT_EQ(t.constants[1].size(), 1);
  EXPECT_EQ(t.length(), 5);
  EXPECT_EQ(t.signals[0].squaredNorm() + t.constants[0].squaredNorm(), 0.0);
}

// ---- compile errors ----------------------------------------------------------------------------

TEST(CompiledFormula, UnknownNameIsACompileErrorThatNamesIt) {
  ExpectCompileError("G(foo <= 1)", {2}, {"foo"});
  ExpectCompileError("q <= 1 & norm(p - obstacle) >= 0.1", {18}, {"obstacle"});
}

TEST(CompiledFormula, UnknownNameInATreeBuiltInCodeIsACompileError) {
  FormulaPtr f = MakeCompare(MakeName("foo"), Comparison::kLessEqual, MakeNumber(1));
  try {
    CompiledFormula::Compile(f, TestSignature());
    ADD_FAILURE() << "compiled";
  } catch (const CompileError& e) {
    EXPECT_NE(std::string(e.what()).find("foo"), std::string::npos) << e.what();
  }
}

TEST(CompiledFormula, DimensionMismatchIsACompileError) {
  // p is 2-D.
  ExpectCompileError("p <= [1, 2, 3]", {0, 2, 5}, {"2", "3"});
  ExpectCompileError("p + [1, 2, 3] <= o", {0, 2, 4}, {"2", "3"});
  ExpectCompileError("norm(p - [1, 2, 3]) <= 1", {0, 4, 5, 7, 9}, {"2", "3"});
  ExpectCompileError("dot(p, [1, 2, 3]) <= 1", {0, 3, 4, 7}, {"2", "3"});
  ExpectCompileError("dist(p, [1, 2, 3]) <= 1", {0, 4, 5, 8}, {"2", "3"});
  ExpectCompileError("G(p == [1, 2, 3])", {2, 4, 7}, {"2", "3"});
}

TEST(CompiledFormula, IndexOrSliceOutOfRangeIsACompileError) {
  ExpectCompileError("p[2] <= 1", {0, 1, 2}, {"2"});
  ExpectCompileError("q <= 1 & o[5] >= 0", {9, 10, 11}, {"5"});
  ExpectCompileError("p[1:3] <= [0, 0]", {0, 1, 2, 4}, {"3"});
  ExpectCompileError("(p - o)[2] <= 1", {0, 1, 3, 7, 8}, {"2"});
}

TEST(CompiledFormula, ParseErrorsPassThrough) {
  EXPECT_THROW(CompiledFormula::Compile("q <= ", TestSignature()), ParseError);
  EXPECT_THROW(CompiledFormula::Compile("G(q <= 1", TestSignature()), ParseError);
}

TEST(CompiledFormula, ScalarsBroadcastInArithmetic) {
  for (const char* text : {"p + 1 <= o", "p * q <= o", "q - p >= o", "p / 2 == o", "2 * o <= p"}) {
    EXPECT_NO_THROW(CompiledFormula::Compile(text, TestSignature())) << text;
  }
}

TEST(CompiledFormula, KeepsTheSignatureAndTheTree) {
  auto f = CompiledFormula::Compile("G(q <= 1)", TestSignature());
  EXPECT_EQ(f->signature().signals().size(), 2u);
  EXPECT_TRUE(f->formula() == *Parse("G(q <= 1)"));
  EXPECT_TRUE(*f->formula_ptr() == *Parse("G(q <= 1)"));
  EXPECT_GE(f->program().semantic.root, 0);
  EXPECT_GE(f->program().nnf.root, 0);
}

// ---- CheckTrace
// ----------------------------------------------------------------------------------

// Distinctive names, so that a message that names the entry can be recognised.
Signature TraceSignature() {
  Signature s;
  s.AddSignal("pos", 3);
  s.AddSignal("roll", 1);
  s.AddConstant("bowl", 3);
  s.AddConstant("gain", 1);
  return s;
}

Trace GoodTrace(int length) {
  Trace t = MakeZeroTrace(TraceSignature(), length);
  for (int i = 0; i < length; ++i) {
    t.signals[0].row(i) << 0.1 * i, -0.1 * i, 0.25;
    t.signals[1](i, 0) = 0.5;
  }
  t.constants[0] << 1, 2, 3;
  t.constants[1] << 7;
  return t;
}

std::shared_ptr<const CompiledFormula> TraceFormula() {
  return CompiledFormula::Compile("G(roll <= 1 & dist(pos, bowl) >= gain)", TraceSignature());
}

// Expects CheckTrace to throw an InputError whose message contains all `needles`.
void ExpectBadTrace(const Trace& trace, const std::vector<std::string>& needles) {
  try {
    TraceFormula()->CheckTrace(trace);
    ADD_FAILURE() << "CheckTrace accepted the trace";
  } catch (const base::InputError& e) {
    for (const std::string& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "'" << needle << "' not in: " << e.what();
    }
  }
}

TEST(CheckTrace, AcceptsAWellShapedFiniteTrace) {
  EXPECT_NO_THROW(TraceFormula()->CheckTrace(GoodTrace(1)));
  EXPECT_NO_THROW(TraceFormula()->CheckTrace(GoodTrace(7)));
}

TEST(CheckTrace, RejectsNonFiniteValuesNamingWhere) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Trace t = GoodTrace(6);
  t.signals[1](4, 0) = nan;
  ExpectBadTrace(t, {"roll", "4"});
  t = GoodTrace(6);
  t.signals[0](3, 2) = -inf;
  ExpectBadTrace(t, {"pos", "3", "2"});
  t = GoodTrace(6);
  t.constants[0](1) = inf;
  ExpectBadTrace(t, {"bowl", "1"});
  t = GoodTrace(6);
  t.constants[1](0) = nan;
  ExpectBadTrace(t, {"gain"});
}

TEST(CheckTrace, RejectsWrongShapesNamingTheEntry) {
  Trace t = GoodTrace(4);
  t.signals[0] = Trace::Matrix::Zero(4, 2);  // pos must be 3-D
  ExpectBadTrace(t, {"pos", "2", "3"});
  t = GoodTrace(4);
  t.constants[0] = Trace::Vector::Zero(5);  // bowl must be 3-D
  ExpectBadTrace(t, {"bowl", "5", "3"});
  t = GoodTrace(4);
  t.signals[1] = Trace::Matrix::Zero(4, 2);  // roll must be scalar
  ExpectBadTrace(t, {"roll"});
  t = GoodTrace(4);
  t.signals.pop_back();  // roll missing
  ExpectBadTrace(t, {});
  t = GoodTrace(4);
  t.constants.push_back(Trace::Vector::Zero(1));  // one constant too many
  ExpectBadTrace(t, {});
  t = GoodTrace(4);
  t.constants.clear();
  ExpectBadTrace(t, {});
}

TEST(CheckTrace, RejectsAnEmptyTrace) {
  ExpectBadTrace(GoodTrace(0), {});
  ExpectBadTrace(Trace{}, {});
}

TEST(CheckTrace, RejectsSignalsOfDifferentLengths) {
  Trace t = GoodTrace(5);
  t.signals[1] = Trace::Matrix::Zero(4, 1);
  ExpectBadTrace(t, {"roll", "4", "5"});
}

TEST(CheckTrace, EvaluatorMethodsCheckTheTrace) {
  auto f = TraceFormula();
  Evaluator eval(f);
  Trace t = GoodTrace(5);
  t.signals[1](2, 0) = std::numeric_limits<double>::quiet_NaN();
  const LossOptions options;
  Trace gradient;
  EXPECT_THROW(eval.Loss(t, options), base::InputError);
  EXPECT_THROW(eval.Satisfied(t), base::InputError);
  EXPECT_THROW(eval.Evaluate(t, options), base::InputError);
  EXPECT_THROW(eval.LossAndGradient(t, options, 0, &gradient), base::InputError);
  EXPECT_THROW(EvaluateBatch(f, {GoodTrace(5), t}, options), base::InputError);
  std::vector<Trace> gradients;
  EXPECT_THROW(LossAndGradientBatch(f, {t}, options, 0, &gradients), base::InputError);
  EXPECT_THROW(eval.Loss(GoodTrace(0), options), base::InputError);
  // The evaluator still works after rejecting bad input.
  EXPECT_NO_THROW(eval.Loss(GoodTrace(5), options));
}

// ---- negation normal form ---------------------------------------------------------------------

bool HasNegationLeft(const std::string& nnf) {
  for (size_t i = 0; i < nnf.size(); ++i) {
    if (nnf[i] == '!' && (i + 1 == nnf.size() || nnf[i + 1] != '=')) return true;
  }
  return nnf.find("->") != std::string::npos;
}

void ExpectNnf(const std::string& text, const std::string& expected_nnf) {
  SCOPED_TRACE(text);
  auto f = CompiledFormula::Compile(text, TestSignature());
  const std::string nnf = f->NnfString();
  FormulaPtr parsed;
  ASSERT_NO_THROW(parsed = Parse(nnf)) << nnf;
  EXPECT_TRUE(*parsed == *Parse(expected_nnf)) << "NNF " << nnf << ", expected " << expected_nnf;
}

TEST(CompiledFormula, NegationNormalFormPushesNegationToTheAtoms) {
  ExpectNnf("!(q <= 1)", "q > 1");
  ExpectNnf("!(q < 1)", "q >= 1");
  ExpectNnf("!(q >= 1)", "q < 1");
  ExpectNnf("!(q > 1)", "q <= 1");
  ExpectNnf("!(q == 1)", "q != 1");
  ExpectNnf("!(q != 1)", "q == 1");
  ExpectNnf("!!(q <= 1)", "q <= 1");
  ExpectNnf("!true", "false");
  ExpectNnf("!false", "true");
  ExpectNnf("!(q <= 1 & c >= 0)", "q > 1 | c < 0");
  ExpectNnf("!(q <= 1 | c >= 0 | q == 0)", "q > 1 & c < 0 & q != 0");
  ExpectNnf("!X(q <= 1)", "WX(q > 1)");
  ExpectNnf("!WX(q <= 1)", "X(q > 1)");
  ExpectNnf("!G(q <= 1)", "F(q > 1)");
  ExpectNnf("!F[1,3](q <= 1)", "G[1,3](q > 1)");
  ExpectNnf("!(q <= 1 U[0,4] c >= 0)", "q > 1 R[0,4] c < 0");
  ExpectNnf("!(q <= 1 R c >= 0)", "q > 1 U c < 0");
  ExpectNnf("!(q <= 1 -> c >= 0)", "q <= 1 & c < 0");
  ExpectNnf("q <= 1 -> c >= 0", "q > 1 | c >= 0");
  ExpectNnf("q <= 1 W c >= 0", "(q <= 1 U c >= 0) | G(q <= 1)");
  ExpectNnf("!(q <= 1 W c >= 0)", "(q <= 1 & c < 0) U (q > 1 & c < 0)");
  ExpectNnf("!(p <= o)", "p[0] > o[0] | p[1] > o[1]");
  ExpectNnf("!(p < o)", "p[0] >= o[0] | p[1] >= o[1]");
}

TEST(CompiledFormula, NegationNormalFormProgramHasOnlyTheAllowedNodes) {
  using internal::NodeKind;
  const std::set<NodeKind> allowed = {
      NodeKind::kTrue,   NodeKind::kFalse,      NodeKind::kLess,         NodeKind::kLessEqual,
      NodeKind::kEqual,  NodeKind::kNotEqual,   NodeKind::kGreaterEqual, NodeKind::kGreater,
      NodeKind::kAnd,    NodeKind::kOr,         NodeKind::kNext,         NodeKind::kWeakNext,
      NodeKind::kAlways, NodeKind::kEventually, NodeKind::kUntil,        NodeKind::kRelease};
  RandomFormulaGenerator gen(4242);
  for (int trial = 0; trial < 500; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    const internal::NodeList& nnf = f->program().nnf;
    ASSERT_GE(nnf.root, 0);
    ASSERT_LT(nnf.root, static_cast<int>(nnf.nodes.size()));
    for (size_t k = 0; k < nnf.nodes.size(); ++k) {
      const internal::FormulaNode& node = nnf.nodes[k];
      EXPECT_TRUE(allowed.count(node.kind)) << ToString(*tree) << ": node " << k;
      for (int child : node.children) EXPECT_LT(child, static_cast<int>(k)) << "children first";
    }
    const std::string text = f->NnfString();
    EXPECT_FALSE(HasNegationLeft(text)) << ToString(*tree) << "\n NNF: " << text;
  }
}

TEST(CompiledFormula, NegationNormalFormHasTheSameVerdictAndLosses) {
  RandomFormulaGenerator gen(99);
  LossOptions options;
  options.gamma = 0.05;
  options.zeta = 0.5;
  options.false_loss = 2;
  for (int trial = 0; trial < 600; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    const std::string nnf_text = f->NnfString();
    std::shared_ptr<const CompiledFormula> nnf;
    try {
      nnf = CompiledFormula::Compile(nnf_text, TestSignature());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "NNF does not compile: " << nnf_text << "\n" << e.what();
      continue;
    }
    Evaluator a(f), b(nnf);
    for (int k = 0; k < 2; ++k) {
      const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/k == 1);
      const int at = gen.UniformInt(0, trace.length() - 1);
      const Evaluation ea = a.Evaluate(trace, options, at);
      const Evaluation eb = b.Evaluate(trace, options, at);
      SCOPED_TRACE("formula " + ToString(*tree) + "\nNNF " + nnf_text + "\nat " +
                   std::to_string(at) + "\n" + test_support::TraceToString(trace));
      EXPECT_EQ(ea.satisfied, eb.satisfied);
      EXPECT_NEAR(ea.exact_loss, eb.exact_loss, 1e-12 * (1 + std::abs(ea.exact_loss)));
      EXPECT_NEAR(ea.loss, eb.loss, 1e-12 * (1 + std::abs(ea.loss)));
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
