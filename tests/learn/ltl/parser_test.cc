// Tests of learn/ltl/parser: the grammar of docs/ltl.md (precedence, associativity,
// word aliases, n-ary chains, terms, parenthesised terms vs formulas), the round trip with
// ToString on random trees, and the error messages (column, caret, what was expected).

#include "learn/ltl/parser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include "base/quote.h"
#include "learn/ltl/ast.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::RandomFormulaGenerator;
using test_support::RandomFormulaOptions;

// ---- tree builders -----------------------------------------------------------------------

TermPtr Name(const char* name) { return MakeName(name); }
TermPtr Num(double value) { return MakeNumber(value); }
TermPtr Op(TermKind kind, TermPtr a) { return MakeTerm(kind, {std::move(a)}); }
TermPtr Op(TermKind kind, TermPtr a, TermPtr b) {
  return MakeTerm(kind, {std::move(a), std::move(b)});
}
FormulaPtr F1(FormulaKind kind, FormulaPtr a, Window window = {}) {
  return MakeFormula(kind, {std::move(a)}, window);
}
FormulaPtr F2(FormulaKind kind, FormulaPtr a, FormulaPtr b, Window window = {}) {
  return MakeFormula(kind, {std::move(a), std::move(b)}, window);
}
FormulaPtr FN(FormulaKind kind, std::vector<FormulaPtr> args) {
  return MakeFormula(kind, std::move(args));
}

// The four atoms the precedence tests combine, as text and as trees.
constexpr const char* kA = "q <= 1";
constexpr const char* kB = "q >= 0";
constexpr const char* kC = "c == 2";
constexpr const char* kD = "p[0] < 1";
FormulaPtr A() { return MakeCompare(Name("q"), Comparison::kLessEqual, Num(1)); }
FormulaPtr B() { return MakeCompare(Name("q"), Comparison::kGreaterEqual, Num(0)); }
FormulaPtr C() { return MakeCompare(Name("c"), Comparison::kEqual, Num(2)); }
FormulaPtr D() { return MakeCompare(MakeIndex(Name("p"), 0), Comparison::kLess, Num(1)); }

// Replaces the placeholders A B C D (as whole words) of `pattern` by the atoms' text.
std::string Fill(const std::string& pattern) {
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    const char ch = pattern[i];
    const bool word_start = i == 0 || !std::isalnum(static_cast<unsigned char>(pattern[i - 1]));
    const bool word_end =
        i + 1 == pattern.size() || !std::isalnum(static_cast<unsigned char>(pattern[i + 1]));
    if (word_start && word_end && ch >= 'A' && ch <= 'D') {
      out += ch == 'A' ? kA : ch == 'B' ? kB : ch == 'C' ? kC : kD;
    } else {
      out += ch;
    }
  }
  return out;
}

void ExpectParsesTo(const std::string& text, const FormulaPtr& expected) {
  SCOPED_TRACE("text: " + text);
  FormulaPtr got;
  ASSERT_NO_THROW(got = Parse(text));
  EXPECT_TRUE(*got == *expected) << "expected " << ToString(*expected) << "\n     got "
                                 << ToString(*got);
}

void ExpectTermParsesTo(const std::string& text, const TermPtr& expected) {
  SCOPED_TRACE("term text: " + text);
  TermPtr got;
  ASSERT_NO_THROW(got = ParseTerm(text));
  EXPECT_TRUE(*got == *expected) << "expected " << ToString(*expected) << "\n     got "
                                 << ToString(*got);
}

// ---- precedence and associativity --------------------------------------------------------

TEST(Parser, UnaryOperatorsBindTighterThanUntil) {
  ExpectParsesTo(Fill("!A U B"), F2(FormulaKind::kUntil, F1(FormulaKind::kNot, A()), B()));
  ExpectParsesTo(Fill("G A U B"), F2(FormulaKind::kUntil, F1(FormulaKind::kAlways, A()), B()));
  ExpectParsesTo(Fill("A U F B"), F2(FormulaKind::kUntil, A(), F1(FormulaKind::kEventually, B())));
  ExpectParsesTo(Fill("X A R WX B"), F2(FormulaKind::kRelease, F1(FormulaKind::kNext, A()),
                                        F1(FormulaKind::kWeakNext, B())));
  ExpectParsesTo(
      Fill("F[1,3] A U[0,2] B"),
      F2(FormulaKind::kUntil, F1(FormulaKind::kEventually, A(), Window{1, 3}), B(), Window{0, 2}));
}

TEST(Parser, NegationAppliesToTheWholeComparison) {
  // `!q <= 1` can only mean !(q <= 1): there are no Boolean terms.
  ExpectParsesTo(Fill("!A & B"), FN(FormulaKind::kAnd, {F1(FormulaKind::kNot, A()), B()}));
}

TEST(Parser, StackedUnaryOperatorsNestRightToLeft) {
  ExpectParsesTo(
      Fill("!X WX F G A"),
      F1(FormulaKind::kNot,
         F1(FormulaKind::kNext, F1(FormulaKind::kWeakNext,
                                   F1(FormulaKind::kEventually, F1(FormulaKind::kAlways, A()))))));
  ExpectParsesTo(
      Fill("G[0,4] F[1,2] A"),
      F1(FormulaKind::kAlways, F1(FormulaKind::kEventually, A(), Window{1, 2}), Window{0, 4}));
}

TEST(Parser, UntilWeakUntilAndReleaseAreRightAssociative) {
  ExpectParsesTo(Fill("A U B U C"),
                 F2(FormulaKind::kUntil, A(), F2(FormulaKind::kUntil, B(), C())));
  ExpectParsesTo(Fill("A W B R C"),
                 F2(FormulaKind::kWeakUntil, A(), F2(FormulaKind::kRelease, B(), C())));
  ExpectParsesTo(Fill("A R[1,2] B U C"),
                 F2(FormulaKind::kRelease, A(), F2(FormulaKind::kUntil, B(), C()), Window{1, 2}));
  ExpectParsesTo(Fill("(A U B) U C"),
                 F2(FormulaKind::kUntil, F2(FormulaKind::kUntil, A(), B()), C()));
}

TEST(Parser, UntilBindsTighterThanAnd) {
  ExpectParsesTo(Fill("A & B U C"),
                 FN(FormulaKind::kAnd, {A(), F2(FormulaKind::kUntil, B(), C())}));
  ExpectParsesTo(Fill("A U B & C"),
                 FN(FormulaKind::kAnd, {F2(FormulaKind::kUntil, A(), B()), C()}));
  ExpectParsesTo(Fill("A W B & C R D"),
                 FN(FormulaKind::kAnd,
                    {F2(FormulaKind::kWeakUntil, A(), B()), F2(FormulaKind::kRelease, C(), D())}));
}

TEST(Parser, AndBindsTighterThanOr) {
  ExpectParsesTo(Fill("A | B & C"), FN(FormulaKind::kOr, {A(), FN(FormulaKind::kAnd, {B(), C()})}));
  ExpectParsesTo(Fill("A & B | C & D"), FN(FormulaKind::kOr, {FN(FormulaKind::kAnd, {A(), B()}),
                                                              FN(FormulaKind::kAnd, {C(), D()})}));
}

TEST(Parser, OrBindsTighterThanImplies) {
  ExpectParsesTo(Fill("A | B -> C | D"), F2(FormulaKind::kImplies, FN(FormulaKind::kOr, {A(), B()}),
                                            FN(FormulaKind::kOr, {C(), D()})));
  ExpectParsesTo(Fill("A -> B & C"),
                 F2(FormulaKind::kImplies, A(), FN(FormulaKind::kAnd, {B(), C()})));
  ExpectParsesTo(Fill("X A -> B"), F2(FormulaKind::kImplies, F1(FormulaKind::kNext, A()), B()));
}

TEST(Parser, ImpliesIsRightAssociative) {
  ExpectParsesTo(Fill("A -> B -> C"),
                 F2(FormulaKind::kImplies, A(), F2(FormulaKind::kImplies, B(), C())));
  ExpectParsesTo(Fill("(A -> B) -> C"),
                 F2(FormulaKind::kImplies, F2(FormulaKind::kImplies, A(), B()), C()));
}

// ---- n-ary chains ------------------------------------------------------------------------

TEST(Parser, ChainOfOneConnectiveIsOneNaryNode) {
  FormulaPtr f = Parse(Fill("A & B & C"));
  ASSERT_EQ(f->kind, FormulaKind::kAnd);
  EXPECT_EQ(f->args.size(), 3u);
  ExpectParsesTo(Fill("A & B & C"), FN(FormulaKind::kAnd, {A(), B(), C()}));
  ExpectParsesTo(Fill("A | B | C | D"), FN(FormulaKind::kOr, {A(), B(), C(), D()}));
  ExpectParsesTo(Fill("A & B & C | D"),
                 FN(FormulaKind::kOr, {FN(FormulaKind::kAnd, {A(), B(), C()}), D()}));
  // Words and symbols of one connective make one chain.
  ExpectParsesTo(Fill("A and B & C"), FN(FormulaKind::kAnd, {A(), B(), C()}));
}

TEST(Parser, ExplicitParenthesesKeepNestedNodes) {
  ExpectParsesTo(Fill("(A & B) & C"),
                 FN(FormulaKind::kAnd, {FN(FormulaKind::kAnd, {A(), B()}), C()}));
  ExpectParsesTo(Fill("A & (B & C)"),
                 FN(FormulaKind::kAnd, {A(), FN(FormulaKind::kAnd, {B(), C()})}));
  ExpectParsesTo(
      Fill("(A | B) | (C | D)"),
      FN(FormulaKind::kOr, {FN(FormulaKind::kOr, {A(), B()}), FN(FormulaKind::kOr, {C(), D()})}));
  ExpectParsesTo(Fill("(A | B) & C"),
                 FN(FormulaKind::kAnd, {FN(FormulaKind::kOr, {A(), B()}), C()}));
}

// ---- words -------------------------------------------------------------------------------

TEST(Parser, WordAliasesMeanTheSymbols) {
  ExpectParsesTo(
      Fill("not A and B or C implies next always eventually D"),
      F2(FormulaKind::kImplies,
         FN(FormulaKind::kOr, {FN(FormulaKind::kAnd, {F1(FormulaKind::kNot, A()), B()}), C()}),
         F1(FormulaKind::kNext, F1(FormulaKind::kAlways, F1(FormulaKind::kEventually, D())))));
  ExpectParsesTo(Fill("A until B"), F2(FormulaKind::kUntil, A(), B()));
  EXPECT_TRUE(*Parse(Fill("always (A implies eventually B)")) == *Parse(Fill("G(A -> F B)")));
  EXPECT_TRUE(*Parse(Fill("not (A or B)")) == *Parse(Fill("!(A | B)")));
}

TEST(Parser, NamesThatStartWithAWordAreNames) {
  ExpectParsesTo("andy <= 1", MakeCompare(Name("andy"), Comparison::kLessEqual, Num(1)));
  ExpectParsesTo("nothing >= 0", MakeCompare(Name("nothing"), Comparison::kGreaterEqual, Num(0)));
  ExpectParsesTo("orbit == 2", MakeCompare(Name("orbit"), Comparison::kEqual, Num(2)));
}

TEST(Parser, ConstantsTrueAndFalse) {
  ExpectParsesTo("true", MakeConstant(true));
  ExpectParsesTo("false", MakeConstant(false));
  ExpectParsesTo("(true)", MakeConstant(true));
  ExpectParsesTo("!true & false", FN(FormulaKind::kAnd, {F1(FormulaKind::kNot, MakeConstant(true)),
                                                         MakeConstant(false)}));
  ExpectParsesTo(Fill("G true U A"),
                 F2(FormulaKind::kUntil, F1(FormulaKind::kAlways, MakeConstant(true)), A()));
}

TEST(Parser, AllSixComparisons) {
  const std::pair<const char*, Comparison> cases[] = {
      {"<", Comparison::kLess},          {"<=", Comparison::kLessEqual},
      {"==", Comparison::kEqual},        {"!=", Comparison::kNotEqual},
      {">=", Comparison::kGreaterEqual}, {">", Comparison::kGreater}};
  for (const auto& [op, comparison] : cases) {
    ExpectParsesTo(std::string("q ") + op + " c", MakeCompare(Name("q"), comparison, Name("c")));
    ExpectParsesTo(std::string("q") + op + "c", MakeCompare(Name("q"), comparison, Name("c")));
    EXPECT_EQ(ToString(comparison), op);
  }
}

TEST(Parser, BoundedWindows) {
  ExpectParsesTo(Fill("G[0,3] A"), F1(FormulaKind::kAlways, A(), Window{0, 3}));
  ExpectParsesTo(Fill("F[2, 2] A"), F1(FormulaKind::kEventually, A(), Window{2, 2}));
  ExpectParsesTo(Fill("A U[1,4] B"), F2(FormulaKind::kUntil, A(), B(), Window{1, 4}));
  ExpectParsesTo(Fill("A R[0,0] B"), F2(FormulaKind::kRelease, A(), B(), Window{0, 0}));
  // An unbounded operator has the window [0, kUnbounded].
  FormulaPtr g = Parse(Fill("G A"));
  EXPECT_EQ(g->window.lo, 0);
  EXPECT_EQ(g->window.hi, Window::kUnbounded);
  EXPECT_FALSE(g->window.bounded());
  EXPECT_TRUE(Parse(Fill("G[0,3] A"))->window.bounded());
  EXPECT_TRUE(Parse(Fill("G[0,0] A"))->window.bounded());
}

// ---- terms -------------------------------------------------------------------------------

TEST(Parser, TermLiteralsNamesIndicesAndSlices) {
  ExpectTermParsesTo("0.5", Num(0.5));
  ExpectTermParsesTo("2", Num(2));
  ExpectTermParsesTo("1e-3", Num(1e-3));
  ExpectTermParsesTo("2.5E+2", Num(250));
  ExpectTermParsesTo("[0.2, 0.3]", MakeVector({0.2, 0.3}));
  ExpectTermParsesTo("[1,2,3]", MakeVector({1, 2, 3}));
  ExpectTermParsesTo("[-1, 2.5]", MakeVector({-1, 2.5}));
  ExpectTermParsesTo("p", Name("p"));
  ExpectTermParsesTo("p[1]", MakeIndex(Name("p"), 1));
  ExpectTermParsesTo("p[3:6]", MakeSlice(Name("p"), 3, 6));
  ExpectTermParsesTo("p[0:2][1]", MakeIndex(MakeSlice(Name("p"), 0, 2), 1));
  ExpectTermParsesTo("(p - o)[0]", MakeIndex(Op(TermKind::kSub, Name("p"), Name("o")), 0));
  ExpectTermParsesTo("d(p)[1]", MakeIndex(Op(TermKind::kDiff, Name("p")), 1));
}

TEST(Parser, TermArithmeticPrecedenceAndAssociativity) {
  ExpectTermParsesTo("2 * q + 1",
                     Op(TermKind::kAdd, Op(TermKind::kMul, Num(2), Name("q")), Num(1)));
  ExpectTermParsesTo("1 + 2 * q",
                     Op(TermKind::kAdd, Num(1), Op(TermKind::kMul, Num(2), Name("q"))));
  ExpectTermParsesTo("q - c - 1",
                     Op(TermKind::kSub, Op(TermKind::kSub, Name("q"), Name("c")), Num(1)));
  ExpectTermParsesTo("q / c / 2",
                     Op(TermKind::kDiv, Op(TermKind::kDiv, Name("q"), Name("c")), Num(2)));
  ExpectTermParsesTo("q - (c - 1)",
                     Op(TermKind::kSub, Name("q"), Op(TermKind::kSub, Name("c"), Num(1))));
  ExpectTermParsesTo("(q + 1) * 2",
                     Op(TermKind::kMul, Op(TermKind::kAdd, Name("q"), Num(1)), Num(2)));
  ExpectTermParsesTo("q ^ 2", MakePow(Name("q"), 2));
  ExpectTermParsesTo("2 * q ^ 3", Op(TermKind::kMul, Num(2), MakePow(Name("q"), 3)));
  ExpectTermParsesTo("norm(p - o) ^ 2",
                     MakePow(Op(TermKind::kNorm, Op(TermKind::kSub, Name("p"), Name("o"))), 2));
  ExpectTermParsesTo("(q + 1) ^ 2", MakePow(Op(TermKind::kAdd, Name("q"), Num(1)), 2));
}

TEST(Parser, TermUnaryMinus) {
  ExpectTermParsesTo("-q", Op(TermKind::kNeg, Name("q")));
  ExpectTermParsesTo("-q + 1", Op(TermKind::kAdd, Op(TermKind::kNeg, Name("q")), Num(1)));
  ExpectTermParsesTo("q * -c", Op(TermKind::kMul, Name("q"), Op(TermKind::kNeg, Name("c"))));
  ExpectTermParsesTo("- -q", Op(TermKind::kNeg, Op(TermKind::kNeg, Name("q"))));
  ExpectTermParsesTo("-(q + 1)", Op(TermKind::kNeg, Op(TermKind::kAdd, Name("q"), Num(1))));
  ExpectTermParsesTo("(-p)[0]", MakeIndex(Op(TermKind::kNeg, Name("p")), 0));
}

TEST(Parser, TermFunctions) {
  ExpectTermParsesTo("norm(p)", Op(TermKind::kNorm, Name("p")));
  ExpectTermParsesTo("abs(q)", Op(TermKind::kAbs, Name("q")));
  ExpectTermParsesTo("sqrt(abs(q))", Op(TermKind::kSqrt, Op(TermKind::kAbs, Name("q"))));
  ExpectTermParsesTo("dot(p, o)", Op(TermKind::kDot, Name("p"), Name("o")));
  ExpectTermParsesTo("dist(p,o)", Op(TermKind::kDist, Name("p"), Name("o")));
  ExpectTermParsesTo("d(p)", Op(TermKind::kDiff, Name("p")));
  ExpectTermParsesTo("norm(d(p))", Op(TermKind::kNorm, Op(TermKind::kDiff, Name("p"))));
  ExpectTermParsesTo(
      "dist(p[0:2], [1, 0]) * 2",
      Op(TermKind::kMul, Op(TermKind::kDist, MakeSlice(Name("p"), 0, 2), MakeVector({1, 0})),
         Num(2)));
}

// ---- parenthesised terms vs formulas -----------------------------------------------------

TEST(Parser, ParenthesisedTermsAndParenthesisedFormulas) {
  ExpectParsesTo("(p - o)[0] <= 1",
                 MakeCompare(MakeIndex(Op(TermKind::kSub, Name("p"), Name("o")), 0),
                             Comparison::kLessEqual, Num(1)));
  ExpectParsesTo("((q <= 1))", A());
  ExpectParsesTo("(q) <= 1", A());
  ExpectParsesTo("((q)) <= (1)", A());
  ExpectParsesTo("((q) <= (1))", A());
  ExpectParsesTo("(q + 1) * 2 <= c",
                 MakeCompare(Op(TermKind::kMul, Op(TermKind::kAdd, Name("q"), Num(1)), Num(2)),
                             Comparison::kLessEqual, Name("c")));
  ExpectParsesTo("(q <= 1) & (q >= 0)", FN(FormulaKind::kAnd, {A(), B()}));
  ExpectParsesTo("G(q <= 1)", F1(FormulaKind::kAlways, A()));
  ExpectParsesTo("!((q) <= 1)", F1(FormulaKind::kNot, A()));
  ExpectParsesTo(
      "(norm(p) <= 1 | q >= 0)",
      FN(FormulaKind::kOr,
         {MakeCompare(Op(TermKind::kNorm, Name("p")), Comparison::kLessEqual, Num(1)), B()}));
  ExpectParsesTo(
      "dist(p, o) >= norm(d(p)) * 2",
      MakeCompare(Op(TermKind::kDist, Name("p"), Name("o")), Comparison::kGreaterEqual,
                  Op(TermKind::kMul, Op(TermKind::kNorm, Op(TermKind::kDiff, Name("p"))), Num(2))));
}

TEST(Parser, PaperSpecsParse) {
  for (const char* text :
       {"G(norm(p - o2)^2 >= 0.1)", "F(p == o2) & F(p == o3)", "G(p[1] >= 0.25 & p[1] <= 0.75)",
        "G(norm(d(p)) <= 0.015)", "(roll <= 0.3) U (dist(pos, container) <= 0.1)",
        "G(dist(pos, bowl) >= 0.15) & F(dist(pos, green) <= 0.02)"}) {
    EXPECT_NO_THROW(Parse(text)) << text;
  }
  ExpectParsesTo(
      "G(norm(p - o2)^2 >= 0.1)",
      F1(FormulaKind::kAlways,
         MakeCompare(MakePow(Op(TermKind::kNorm, Op(TermKind::kSub, Name("p"), Name("o2"))), 2),
                     Comparison::kGreaterEqual, Num(0.1))));
}

TEST(Parser, RecordsSourceColumns) {
  FormulaPtr f = Parse("q <= 1 & G p[0] >= 0");
  ASSERT_EQ(f->kind, FormulaKind::kAnd);
  ASSERT_EQ(f->args.size(), 2u);
  EXPECT_EQ(f->args[1]->kind, FormulaKind::kAlways);
  EXPECT_EQ(f->args[1]->column, 9);
  EXPECT_EQ(f->args[0]->lhs->column, 0);
  EXPECT_EQ(f->args[0]->rhs->column, 5);
}

// ---- round trip ----------------------------------------------------------------------------

TEST(Parser, ParseOfToStringGivesTheSameTreeOnRandomTrees) {
  RandomFormulaOptions options;
  options.exotic_numbers = true;
  options.max_term_depth = 3;
  RandomFormulaGenerator gen(20240601, options);
  constexpr int kNumTrials = 6000;
  int failures = 0;
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    const std::string text = ToString(*tree);
    FormulaPtr parsed;
    try {
      parsed = Parse(text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": ToString gave text that does not parse: " << text
                    << "\n"
                    << e.what();
      ++failures;
      continue;
    }
    if (!(*parsed == *tree)) {
      ADD_FAILURE() << "trial " << trial << ": Parse(ToString(tree)) != tree\n  text:   " << text
                    << "\n  parsed: " << ToString(*parsed);
      ++failures;
      continue;
    }
    // ToString(Parse(s)) is a fixed point.
    if (ToString(*parsed) != text) {
      ADD_FAILURE() << "trial " << trial << ": ToString(Parse(s)) != s\n  s: " << text
                    << "\n  got: " << ToString(*parsed);
      ++failures;
    }
  }
}

TEST(Parser, ParseTermOfToStringGivesTheSameTermOnRandomTerms) {
  RandomFormulaOptions options;
  options.exotic_numbers = true;
  RandomFormulaGenerator gen(777, options);
  int failures = 0;
  for (int trial = 0; trial < 3000 && failures < 10; ++trial) {
    TermPtr term = gen.Term(gen.UniformInt(1, 2), gen.UniformInt(0, 4));
    const std::string text = ToString(*term);
    try {
      TermPtr parsed = ParseTerm(text);
      if (!(*parsed == *term) || ToString(*parsed) != text) {
        ADD_FAILURE() << "term round trip failed: " << text << " -> " << ToString(*parsed);
        ++failures;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "ToString gave a term that does not parse: " << text << "\n" << e.what();
      ++failures;
    }
  }
}

TEST(Parser, ToStringOfParseIsAFixedPointOnHandWrittenText) {
  for (const char* raw :
       {"not q <= 1 and (q >= 0 or c == 2)", "always (eventually (q<=1))",
        "((q <= 1)) until ((q >= 0))", "q <= 1 U (q >= 0 U c == 2)", "(q <= 1 U q >= 0) U c == 2",
        "((q <= 1 & q >= 0) & c == 2)", "q<=1->q>=0->c==2", "((q<=1->q>=0))->c==2",
        "G[0,3](F[1, 2] (p[0] < 1))", "-(-(q)) <= ((1))", "(p - o)[0] <= 1 - -q",
        "norm(p - [1, -2.5]) ^ 2 >= 0.1", "q <= 1 W q >= 0 R[1,3] c != 0", "X WX !true | false",
        "dot(p, o) / (abs(q) + 0.5) > d(q)", "sqrt(abs(q)) * 2 ^ 3 < 8"}) {
    SCOPED_TRACE(raw);
    FormulaPtr f;
    ASSERT_NO_THROW(f = Parse(raw));
    const std::string once = ToString(*f);
    FormulaPtr g;
    ASSERT_NO_THROW(g = Parse(once)) << once;
    EXPECT_TRUE(*g == *f) << once;
    EXPECT_EQ(ToString(*g), once);
  }
}

// ---- errors ----------------------------------------------------------------------------------

std::vector<std::string> SplitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// Checks the ParseError format: "column N: ..." (N = column() + 1), the text on the next line
// and a caret exactly under the character at column().
void ExpectWellFormedError(const std::string& text, const ParseError& e) {
  const std::string what = e.what();
  SCOPED_TRACE("text: '" + text + "'\nwhat():\n" + what);
  const std::string head = "column " + std::to_string(e.column() + 1) + ":";
  EXPECT_EQ(what.rfind(head, 0), 0u) << "what() must start with '" << head << "'";
  EXPECT_FALSE(e.reason().empty());
  EXPECT_NE(what.find(e.reason()), std::string::npos) << "what() must contain reason()";
  EXPECT_GE(e.column(), 0);
  EXPECT_LE(e.column(), static_cast<int>(text.size()));
  EXPECT_EQ(what, FormatSourceError(text, e.column(), e.reason()));
  if (text.empty()) return;  // nothing to show a caret under
  const std::vector<std::string> lines = SplitLines(what);
  ASSERT_EQ(lines.size(), 3u);
  // The second line is the text around the column, escaped (base::ExcerptAround); a short text
  // of printable characters is shown whole, byte for byte.
  const base::Excerpt excerpt = base::ExcerptAround(text, static_cast<size_t>(e.column()));
  const std::string& text_line = lines[1];
  ASSERT_GE(text_line.size(), excerpt.text.size());
  const size_t prefix = text_line.size() - excerpt.text.size();
  EXPECT_EQ(text_line.substr(prefix), excerpt.text) << "second line must show the text";
  const bool printable = std::all_of(text.begin(), text.end(), [](char c) {
    return std::isprint(static_cast<unsigned char>(c)) != 0;
  });
  if (printable && text.size() <= 72) {
    EXPECT_EQ(excerpt.text, text);
  }
  for (const char c : text_line) {
    EXPECT_TRUE(std::isprint(static_cast<unsigned char>(c))) << "unprintable byte " << int(c);
  }
  const std::string& caret_line = lines[2];
  const size_t caret = caret_line.find('^');
  ASSERT_NE(caret, std::string::npos) << "third line must have a caret";
  EXPECT_EQ(caret, prefix + excerpt.caret) << "caret must be under column " << e.column();
  EXPECT_EQ(caret_line.find_first_not_of(' '), caret) << "only spaces before the caret";
}

// Parses `text`, expecting a ParseError at one of `columns` (0-based); returns the error.
ParseError ExpectParseError(const std::string& text, std::vector<int> columns,
                            bool term_only = false) {
  try {
    if (term_only) {
      ParseTerm(text);
    } else {
      Parse(text);
    }
  } catch (const ParseError& e) {
    ExpectWellFormedError(text, e);
    bool ok = columns.empty();
    for (int c : columns) ok = ok || e.column() == c;
    std::string wanted;
    for (int c : columns) wanted += std::to_string(c) + " ";
    EXPECT_TRUE(ok) << "text '" << text << "': error at 0-based column " << e.column()
                    << ", expected one of { " << wanted << "}\n"
                    << e.what();
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "text '" << text
                  << "': expected ParseError, got another exception: " << e.what();
    return ParseError(text, 0, "not a ParseError");
  }
  ADD_FAILURE() << "text '" << text << "': expected ParseError, but it parsed";
  return ParseError(text, 0, "no error");
}

TEST(ParseError, FormatNamesTheOneBasedColumnAndPutsACaretUnderTheText) {
  const std::string text = "G(p & q";
  const std::string formatted = FormatSourceError(text, 6, "expected ')', got end of input");
  const std::vector<std::string> lines = SplitLines(formatted);
  ASSERT_EQ(lines.size(), 3u) << formatted;
  EXPECT_EQ(lines[0], "column 7: expected ')', got end of input");
  ASSERT_GE(lines[1].size(), text.size());
  const size_t prefix = lines[1].size() - text.size();
  EXPECT_EQ(lines[1].substr(prefix), text);
  EXPECT_EQ(lines[2], std::string(prefix + 6, ' ') + "^");

  const ParseError e(text, 6, "expected ')'");
  EXPECT_EQ(e.column(), 6);
  EXPECT_EQ(e.reason(), "expected ')'");
  EXPECT_EQ(std::string(e.what()), FormatSourceError(text, 6, "expected ')'"));
}

TEST(ParseError, LongFormulaIsShownAsAWindowWithTheCaretUnderTheError) {
  // About 10,000 characters: "q + q + ... + q $ 1", the error at the '$'.
  std::string text = "q";
  while (text.size() < 10'000) text += " + q";
  const size_t dollar = text.size() + 1;
  text += " $ 1 <= 2";
  const ParseError e = ExpectParseError(text, {static_cast<int>(dollar)});
  const std::string what = e.what();
  EXPECT_LT(what.size(), 200u) << what;
  const std::vector<std::string> lines = SplitLines(what);
  ASSERT_EQ(lines.size(), 3u) << what;
  EXPECT_EQ(lines[0], "column " + std::to_string(dollar + 1) + ": unexpected character '$'");
  const size_t caret = lines[2].find('^');
  ASSERT_LT(caret, lines[1].size());
  EXPECT_EQ(lines[1][caret], '$') << what;
  EXPECT_NE(lines[1].find("..."), std::string::npos) << "the cut must be marked";
}

TEST(ParseError, UnprintableBytesAreEscapedAndTheCaretStaysAligned) {
  const ParseError e = ExpectParseError("q\t<= 1 \xff\x01", {7});
  const std::vector<std::string> lines = SplitLines(e.what());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "column 8: unexpected byte 255");
  EXPECT_EQ(lines[1], "  q\\t<= 1 \\xff\\x01");
  EXPECT_EQ(lines[2], std::string(2 + 8, ' ') + "^");  // under the '\\' of \\xff
}

TEST(ParseError, UnexpectedCharacterIsPointedAtExactly) {
  const ParseError e = ExpectParseError("q <= 1 $ q >= 0", {7});
  EXPECT_NE(std::string(e.what()).find("column 8"), std::string::npos);
  ExpectParseError("q <= 1 & & q >= 0", {9});
  ExpectParseError("q <== 1", {4});
  ExpectParseError("q < = 1", {4});
  ExpectParseError("q <= 1 \x01", {7});
  ExpectParseError("q <= 1 & \xff", {9});
  ExpectParseError("q <= 1 & q >= 0 | | c == 0", {18});
  ExpectParseError("G(q <= 1 &)", {10});
}

TEST(ParseError, ErrorSaysWhatWasExpected) {
  for (const char* text : {"q <= 1 &", "q <= ", "G(q <= 1", "q", "G", "q <= 1 U"}) {
    try {
      Parse(text);
      ADD_FAILURE() << "parsed: " << text;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos)
          << "text '" << text << "': " << e.what();
    }
  }
}

TEST(ParseError, MissingOperandAtEndOfInput) {
  ExpectParseError("q <= 1 &", {8});
  ExpectParseError("q <= ", {5});
  ExpectParseError("G", {1});
  ExpectParseError("q <= 1 U", {8});
  ExpectParseError("q <= 1 ->", {9});
  ExpectParseError("q", {1});  // a term is not a formula: a comparison was expected
}

TEST(ParseError, TrailingText) {
  const ParseError e = ExpectParseError("q <= 1 q", {7});
  EXPECT_NE(std::string(e.what()).find("column 8"), std::string::npos);
  ExpectParseError("q <= 1)", {6});
  ExpectParseError("q <= 1 & q >= 0 )", {16});
  ExpectParseError("true false", {5});
  ExpectParseError("q + 1 q", {6}, /*term_only=*/true);
}

TEST(ParseError, EmptyInput) {
  const ParseError e = ExpectParseError("", {0});
  EXPECT_EQ(std::string(e.what()).rfind("column 1:", 0), 0u) << e.what();
  ExpectParseError("   ", {0, 1, 2, 3});
  ExpectParseError("", {0}, /*term_only=*/true);
}

TEST(ParseError, UnterminatedParentheses) {
  // Either the end of the text or the unmatched parenthesis is a fair place to point at.
  ExpectParseError("G(q <= 1", {8, 1});
  ExpectParseError("(q <= 1", {7, 0});
  ExpectParseError("((q <= 1)", {9, 0});
  ExpectParseError("norm(p <= 1", {7, 4});
  ExpectParseError("q <= [1, 2", {10, 5});
  ExpectParseError("p[0 <= 1", {4, 1});
}

TEST(ParseError, WindowWithLowerBoundAboveUpperBound) {
  const ParseError e = ExpectParseError("G[3,1] q <= 1", {0, 1, 2, 3, 4, 5});
  EXPECT_FALSE(e.reason().empty());
  ExpectParseError("q <= 1 U[5,2] q >= 0", {7, 8, 9, 10, 11, 12});
  ExpectParseError("F[-1,2] q <= 1", {0, 1, 2, 3});
  ExpectParseError("F[1.5,2] q <= 1", {0, 1, 2});
  ExpectParseError("G[1,] q <= 1", {4});
  ExpectParseError("G[1 2] q <= 1", {4});
}

TEST(ParseError, WindowsOnlyOnGFURAndNotOnXOrW) {
  // `[0,2]` after W or X reads as a vector literal term: the error is at '[' or at the 'q'
  // where a comparison was expected.
  ExpectParseError("q <= 1 W[0,2] q >= 0", {8, 14});
  ExpectParseError("X[0,2] q <= 1", {1, 7});
}

TEST(ParseError, SliceWithFirstNotBelowLast) {
  ExpectParseError("p[2:1] <= 1", {0, 1, 2, 3, 4, 5});
  ExpectParseError("p[1:1] <= 1", {0, 1, 2, 3, 4, 5});
  ExpectParseError("p[-1] <= 1", {0, 1, 2});
  ExpectParseError("p[0.5] <= 1", {1, 2});
}

TEST(ParseError, UnknownFunctionIsNamed) {
  const ParseError e = ExpectParseError("foo(q) <= 1", {0, 3});
  EXPECT_NE(std::string(e.what()).find("foo"), std::string::npos) << e.what();
  const ParseError e2 = ExpectParseError("q <= sin(q)", {5, 8});
  EXPECT_NE(std::string(e2.what()).find("sin"), std::string::npos) << e2.what();
}

TEST(ParseError, WrongNumberOfFunctionArguments) {
  ExpectParseError("norm(p, o) <= 1", {}, false);
  ExpectParseError("dist(p) <= 1", {}, false);
  ExpectParseError("dot(p) <= 1", {}, false);
}

TEST(ParseError, ExponentMustBeAConstant) { ExpectParseError("q ^ q <= 1", {4}); }

// ---- depth limits ----------------------------------------------------------------------------

std::string Repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(Parser, NestingWellBelowTheLimitParses) {
  // kMaxParseDepth bounds how deep parentheses and operators nest: every kind of nesting up
  // to well below it parses.
  for (int depth : {50, 63, 100, 200}) {
    ASSERT_LT(depth, kMaxParseDepth);
    SCOPED_TRACE("nesting depth " + std::to_string(depth));
    ExpectParsesTo(Repeat("(", depth) + "q <= 1" + Repeat(")", depth), A());
    EXPECT_NO_THROW(Parse("q <= " + Repeat("(", depth) + "1" + Repeat(")", depth)));
    EXPECT_NO_THROW(Parse("q <= " + Repeat("abs(", depth) + "1" + Repeat(")", depth)));
    FormulaPtr nots;
    ASSERT_NO_THROW(nots = Parse(Repeat("!", depth) + "q <= 1"));
    EXPECT_EQ(FormulaDepth(*nots), depth + 1);
    EXPECT_NO_THROW(Parse("q <= " + Repeat("-", depth) + "1"));
    EXPECT_NO_THROW(Parse(Repeat("G ", depth) + "q <= 1"));
    EXPECT_NO_THROW(Parse(Repeat("q <= 1 U ", depth) + "q <= 1"));
  }
}

TEST(Parser, NestingDeeperThanTheLimitIsAParseErrorNotACrash) {
  for (int depth : {kMaxParseDepth + 10, 20000}) {  // 20000 overflows an unlimited parser
    SCOPED_TRACE(depth);
    const std::vector<std::string> texts = {
        Repeat("(", depth) + "q <= 1" + Repeat(")", depth),
        Repeat("!", depth) + "q <= 1",
        Repeat("G ", depth) + "q <= 1",
        Repeat("not ", depth) + "q <= 1",
        "q <= " + Repeat("-", depth) + "1",
        "q <= " + Repeat("(", depth) + "1" + Repeat(")", depth),
        "q <= " + Repeat("norm(", depth) + "p" + Repeat(")", depth),
        Repeat("q <= 1 U ", depth) + "q <= 1",
        Repeat("q <= 1 -> ", depth) + "q <= 1",
        Repeat("(", depth),  // unterminated as well as too deep
    };
    for (const std::string& text : texts) {
      try {
        Parse(text);
        ADD_FAILURE() << "nesting " << depth << " parsed: " << text.substr(0, 40) << "...";
      } catch (const ParseError& e) {
        EXPECT_GE(e.column(), 0);
      }
    }
  }
}

TEST(Parser, LongFlatChainsDoNotCrash) {
  // A chain of one connective is one node, however long.
  constexpr int kLength = 10000;
  FormulaPtr f = Parse("q <= 1" + Repeat(" & q <= 1", kLength - 1));
  ASSERT_EQ(f->kind, FormulaKind::kAnd);
  EXPECT_EQ(static_cast<int>(f->args.size()), kLength);
  EXPECT_EQ(FormulaSize(*f), kLength + 1);
  EXPECT_EQ(FormulaDepth(*f), 2);
  // A long left-associative sum either parses or is rejected as too deep; never a crash.
  try {
    FormulaPtr g = Parse("q" + Repeat(" + q", kLength) + " <= 1");
    EXPECT_EQ(g->kind, FormulaKind::kCompare);
  } catch (const ParseError&) {
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
