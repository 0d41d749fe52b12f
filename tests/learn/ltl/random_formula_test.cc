// Tests of the test support tests/learn/ltl/random_formula: the generator is deterministic per
// seed, its formulas compile against the test signature, and over a few thousand draws it
// uses every operator, comparison and term kind (so the property tests cover them all).

#include "tests/learn/ltl/random_formula.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "learn/ltl/compile.h"

namespace ltldmp::learn::ltl::test_support {
namespace {

struct Census {
  std::set<FormulaKind> formulas;
  std::set<TermKind> terms;
  std::set<Comparison> comparisons;
  std::set<size_t> nary_sizes;
  std::set<std::string> names;
  std::set<int> powers;
  int bounded[4] = {0, 0, 0, 0};    // G F U R with a window
  int unbounded[4] = {0, 0, 0, 0};  // G F U R without
  int past_end = 0;                 // windows with hi >= 12 (beyond every trace)
  int vector_atoms = 0, scalar_atoms = 0;

  void Add(const Term& t) {
    terms.insert(t.kind);
    if (t.kind == TermKind::kName) names.insert(t.name);
    if (t.kind == TermKind::kPow) powers.insert(static_cast<int>(t.numbers[0]));
    for (const TermPtr& a : t.args) Add(*a);
  }
  void Add(const Formula& f) {
    formulas.insert(f.kind);
    if (f.kind == FormulaKind::kCompare) {
      comparisons.insert(f.comparison);
      (TermDim(*f.lhs) > 1 ? vector_atoms : scalar_atoms)++;
      Add(*f.lhs);
      Add(*f.rhs);
    }
    if (f.kind == FormulaKind::kAnd || f.kind == FormulaKind::kOr) nary_sizes.insert(f.args.size());
    int slot = -1;
    if (f.kind == FormulaKind::kAlways) slot = 0;
    if (f.kind == FormulaKind::kEventually) slot = 1;
    if (f.kind == FormulaKind::kUntil) slot = 2;
    if (f.kind == FormulaKind::kRelease) slot = 3;
    if (slot >= 0) {
      (f.window.bounded() ? bounded : unbounded)[slot]++;
      if (f.window.bounded() && f.window.hi >= 12) ++past_end;
    }
    for (const FormulaPtr& a : f.args) Add(*a);
  }
};

TEST(RandomFormula, SameSeedGivesTheSameFormulasAndTraces) {
  RandomFormulaGenerator a(123), b(123), c(124);
  bool all_same_as_c = true;
  for (int i = 0; i < 50; ++i) {
    const std::string fa = ToString(*a.Formula());
    EXPECT_EQ(fa, ToString(*b.Formula()));
    all_same_as_c = all_same_as_c && fa == ToString(*c.Formula());
    const Trace ta = a.RandomTrace(5, i % 2), tb = b.RandomTrace(5, i % 2);
    c.RandomTrace(5, i % 2);
    EXPECT_EQ(TraceToString(ta), TraceToString(tb));
  }
  EXPECT_FALSE(all_same_as_c);
}

TEST(RandomFormula, UsesEveryOperatorAndCompiles) {
  RandomFormulaGenerator gen(1);
  Census census;
  for (int i = 0; i < 3000; ++i) {
    FormulaPtr f = gen.Formula();
    ASSERT_LE(FormulaDepth(*f), 4) << ToString(*f);
    ASSERT_NO_THROW(CompiledFormula::Compile(f, TestSignature())) << ToString(*f);
    census.Add(*f);
  }
  for (FormulaKind k :
       {FormulaKind::kTrue, FormulaKind::kFalse, FormulaKind::kCompare, FormulaKind::kNot,
        FormulaKind::kAnd, FormulaKind::kOr, FormulaKind::kImplies, FormulaKind::kNext,
        FormulaKind::kWeakNext, FormulaKind::kAlways, FormulaKind::kEventually, FormulaKind::kUntil,
        FormulaKind::kWeakUntil, FormulaKind::kRelease}) {
    EXPECT_TRUE(census.formulas.count(k)) << "formula kind " << static_cast<int>(k);
  }
  for (TermKind k :
       {TermKind::kNumber, TermKind::kVector, TermKind::kName, TermKind::kIndex, TermKind::kSlice,
        TermKind::kAdd, TermKind::kSub, TermKind::kMul, TermKind::kDiv, TermKind::kNeg,
        TermKind::kPow, TermKind::kNorm, TermKind::kAbs, TermKind::kSqrt, TermKind::kDot,
        TermKind::kDist, TermKind::kDiff}) {
    EXPECT_TRUE(census.terms.count(k)) << "term kind " << static_cast<int>(k);
  }
  EXPECT_EQ(census.comparisons.size(), 6u);
  EXPECT_EQ(census.nary_sizes, (std::set<size_t>{2, 3, 4}));
  EXPECT_EQ(census.names, (std::set<std::string>{"p", "q", "o", "c"}));
  EXPECT_EQ(census.powers, (std::set<int>{1, 2, 3}));
  for (int slot = 0; slot < 4; ++slot) {
    EXPECT_GT(census.bounded[slot], 20) << "GFUR"[slot];
    EXPECT_GT(census.unbounded[slot], 20) << "GFUR"[slot];
  }
  EXPECT_GT(census.past_end, 20);
  EXPECT_GT(census.vector_atoms, 1000);
  EXPECT_GT(census.scalar_atoms, 1000);
}

TEST(RandomFormula, SmoothAndScalarModesCompile) {
  RandomFormulaOptions smooth;
  smooth.smooth = true;
  RandomFormulaGenerator gen(2, smooth);
  for (int i = 0; i < 1000; ++i) {
    FormulaPtr f = gen.Formula();
    ASSERT_NO_THROW(CompiledFormula::Compile(f, TestSignature())) << ToString(*f);
  }
  RandomFormulaOptions scalar;
  scalar.scalar_atoms_only = true;
  RandomFormulaGenerator sgen(3, scalar);
  Signature q_only;
  q_only.AddSignal("q", 1);
  for (int i = 0; i < 1000; ++i) {
    FormulaPtr f = sgen.Formula();
    Census census;
    census.Add(*f);
    EXPECT_TRUE(census.names.empty() || census.names == std::set<std::string>{"q"});
    ASSERT_NO_THROW(CompiledFormula::Compile(f, q_only)) << ToString(*f);
  }
}

TEST(RandomFormula, TracesHaveTheSignatureShapeAndGridOrContinuousValues) {
  RandomFormulaGenerator gen(4);
  const auto f = CompiledFormula::Compile("true", TestSignature());
  std::set<int> lengths;
  bool off_grid = false;
  for (int i = 0; i < 500; ++i) {
    const int length = gen.RandomLength();
    lengths.insert(length);
    const Trace grid = gen.RandomTrace(length, false);
    ASSERT_NO_THROW(f->CheckTrace(grid));
    EXPECT_EQ(grid.length(), length);
    for (int k = 0; k < NumTraceEntries(grid); ++k) {
      const double v = TraceEntry(grid, k);
      EXPECT_EQ(v * 4, std::round(v * 4));
      EXPECT_LE(std::abs(v), 1);
    }
    const Trace cont = gen.RandomTrace(length, true);
    for (int k = 0; k < NumTraceEntries(cont); ++k) {
      const double v = TraceEntry(cont, k);
      EXPECT_LE(std::abs(v), 1);
      off_grid = off_grid || v * 4 != std::round(v * 4);
    }
  }
  EXPECT_EQ(*lengths.begin(), 1);
  EXPECT_EQ(*lengths.rbegin(), 12);
  EXPECT_TRUE(off_grid);
}

}  // namespace
}  // namespace ltldmp::learn::ltl::test_support
