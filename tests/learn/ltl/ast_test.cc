// Tests of learn/ltl/ast: the builders, structural equality (columns ignored, numbers exact),
// size and depth, and ToString (symbolic operators, parentheses exactly where the tree needs
// them; checked by parsing the text back).

#include "learn/ltl/ast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "learn/ltl/parser.h"

namespace ltldmp::learn::ltl {
namespace {

FormulaPtr Atom(const char* name, double bound) {
  return MakeCompare(MakeName(name), Comparison::kLessEqual, MakeNumber(bound));
}

TEST(Ast, BuildersFillTheDocumentedFields) {
  TermPtr n = MakeNumber(2.5, 3);
  EXPECT_EQ(n->kind, TermKind::kNumber);
  ASSERT_EQ(n->numbers.size(), 1u);
  EXPECT_EQ(n->numbers[0], 2.5);
  EXPECT_EQ(n->column, 3);

  TermPtr v = MakeVector({1, -2});
  EXPECT_EQ(v->kind, TermKind::kVector);
  EXPECT_EQ(v->numbers, (std::vector<double>{1, -2}));

  TermPtr s = MakeSlice(MakeName("p"), 1, 3);
  EXPECT_EQ(s->kind, TermKind::kSlice);
  EXPECT_EQ(s->first, 1);
  EXPECT_EQ(s->last, 3);
  ASSERT_EQ(s->args.size(), 1u);
  EXPECT_EQ(s->args[0]->name, "p");

  TermPtr i = MakeIndex(MakeName("p"), 1);
  EXPECT_EQ(i->kind, TermKind::kIndex);
  EXPECT_EQ(i->first, 1);

  TermPtr pw = MakePow(MakeName("q"), 3);
  EXPECT_EQ(pw->kind, TermKind::kPow);
  ASSERT_EQ(pw->numbers.size(), 1u);
  EXPECT_EQ(pw->numbers[0], 3);

  FormulaPtr g = MakeFormula(FormulaKind::kAlways, {Atom("q", 1)}, Window{1, 4}, 7);
  EXPECT_EQ(g->kind, FormulaKind::kAlways);
  EXPECT_EQ(g->window, (Window{1, 4}));
  EXPECT_EQ(g->column, 7);
  ASSERT_EQ(g->args.size(), 1u);

  FormulaPtr c = MakeCompare(MakeName("q"), Comparison::kNotEqual, MakeNumber(0));
  EXPECT_EQ(c->kind, FormulaKind::kCompare);
  EXPECT_EQ(c->comparison, Comparison::kNotEqual);
  EXPECT_EQ(MakeConstant(true)->kind, FormulaKind::kTrue);
  EXPECT_EQ(MakeConstant(false)->kind, FormulaKind::kFalse);
}

TEST(Ast, EqualityIgnoresColumns) {
  EXPECT_TRUE(*MakeNumber(1, 0) == *MakeNumber(1, 9));
  EXPECT_TRUE(*MakeName("q", 0) == *MakeName("q", 4));
  FormulaPtr a = MakeCompare(MakeName("q", 0), Comparison::kLess, MakeNumber(1, 4), 0);
  FormulaPtr b = MakeCompare(MakeName("q", 5), Comparison::kLess, MakeNumber(1, 9), 5);
  EXPECT_TRUE(*a == *b);
  EXPECT_TRUE(*MakeFormula(FormulaKind::kNot, {a}, {}, 0) ==
              *MakeFormula(FormulaKind::kNot, {b}, {}, 3));
}

TEST(Ast, EqualityComparesNumbersExactly) {
  const double x = 0.1;
  EXPECT_FALSE(*MakeNumber(x) == *MakeNumber(std::nextafter(x, 1.0)));
  EXPECT_FALSE(*MakeVector({1, 2}) == *MakeVector({1, std::nextafter(2.0, 3.0)}));
  EXPECT_FALSE(*MakeVector({1, 2}) == *MakeVector({1, 2, 3}));
  EXPECT_FALSE(*MakePow(MakeName("q"), 2) == *MakePow(MakeName("q"), 3));
}

TEST(Ast, EqualityComparesStructure) {
  EXPECT_FALSE(*MakeName("p") == *MakeName("q"));
  EXPECT_FALSE(*MakeIndex(MakeName("p"), 0) == *MakeIndex(MakeName("p"), 1));
  EXPECT_FALSE(*MakeSlice(MakeName("p"), 0, 2) == *MakeSlice(MakeName("p"), 0, 1));
  EXPECT_FALSE(*MakeTerm(TermKind::kAdd, {MakeName("p"), MakeName("o")}) ==
               *MakeTerm(TermKind::kSub, {MakeName("p"), MakeName("o")}));
  EXPECT_FALSE(*MakeTerm(TermKind::kSub, {MakeName("p"), MakeName("o")}) ==
               *MakeTerm(TermKind::kSub, {MakeName("o"), MakeName("p")}));
  EXPECT_FALSE(*MakeNumber(1) == *MakeVector({1}));

  FormulaPtr a = Atom("q", 1), b = Atom("q", 2), c = Atom("q", 3);
  EXPECT_FALSE(*MakeCompare(MakeName("q"), Comparison::kLess, MakeNumber(1)) == *a);
  EXPECT_FALSE(*MakeFormula(FormulaKind::kAnd, {a, b}) ==
               *MakeFormula(FormulaKind::kAnd, {a, b, c}));
  EXPECT_FALSE(*MakeFormula(FormulaKind::kAnd, {a, b}) == *MakeFormula(FormulaKind::kOr, {a, b}));
  EXPECT_FALSE(*MakeFormula(FormulaKind::kAlways, {a}, Window{0, 3}) ==
               *MakeFormula(FormulaKind::kAlways, {a}, Window{0, 4}));
  EXPECT_FALSE(*MakeFormula(FormulaKind::kAlways, {a}, Window{0, 3}) ==
               *MakeFormula(FormulaKind::kAlways, {a}));
  EXPECT_FALSE(*MakeFormula(FormulaKind::kUntil, {a, b}) ==
               *MakeFormula(FormulaKind::kWeakUntil, {a, b}));
  EXPECT_FALSE(*MakeFormula(FormulaKind::kNext, {a}) == *MakeFormula(FormulaKind::kWeakNext, {a}));
  EXPECT_TRUE(*MakeFormula(FormulaKind::kAnd, {a, b}) != *MakeFormula(FormulaKind::kAnd, {b, a}));
}

TEST(Ast, SizeCountsFormulaNodesAndDepthTheDeepestNesting) {
  FormulaPtr a = Atom("q", 1);
  EXPECT_EQ(FormulaSize(*a), 1);
  EXPECT_EQ(FormulaDepth(*a), 1);
  FormulaPtr g = MakeFormula(FormulaKind::kAlways,
                             {MakeFormula(FormulaKind::kAnd, {a, Atom("q", 2), Atom("c", 0)})});
  EXPECT_EQ(FormulaSize(*g), 5);
  EXPECT_EQ(FormulaDepth(*g), 3);
  FormulaPtr u = MakeFormula(FormulaKind::kUntil, {MakeFormula(FormulaKind::kNot, {a}), g});
  EXPECT_EQ(FormulaSize(*u), 1 + 2 + 5);
  EXPECT_EQ(FormulaDepth(*u), 4);
}

// ToString must print `tree` so that Parse gives `tree` back.
void ExpectPrintsBack(const FormulaPtr& tree) {
  const std::string text = ToString(*tree);
  SCOPED_TRACE("text: " + text);
  FormulaPtr parsed;
  ASSERT_NO_THROW(parsed = Parse(text));
  EXPECT_TRUE(*parsed == *tree) << "parsed back as " << ToString(*parsed);
}

void ExpectTermPrintsBack(const TermPtr& term) {
  const std::string text = ToString(*term);
  SCOPED_TRACE("term text: " + text);
  TermPtr parsed;
  ASSERT_NO_THROW(parsed = ParseTerm(text));
  EXPECT_TRUE(*parsed == *term) << "parsed back as " << ToString(*parsed);
}

TEST(Ast, ToStringParenthesisesNestedChainsOfOneConnective) {
  FormulaPtr a = Atom("q", 1), b = Atom("q", 2), c = Atom("c", 0);
  using K = FormulaKind;
  ExpectPrintsBack(MakeFormula(K::kAnd, {MakeFormula(K::kAnd, {a, b}), c}));
  ExpectPrintsBack(MakeFormula(K::kAnd, {a, MakeFormula(K::kAnd, {b, c})}));
  ExpectPrintsBack(MakeFormula(K::kOr, {MakeFormula(K::kOr, {a, b}), MakeFormula(K::kOr, {b, c})}));
  ExpectPrintsBack(MakeFormula(K::kAnd, {MakeFormula(K::kOr, {a, b}), c}));
  ExpectPrintsBack(MakeFormula(K::kOr, {MakeFormula(K::kAnd, {a, b}), c}));
  ExpectPrintsBack(MakeFormula(K::kImplies, {MakeFormula(K::kImplies, {a, b}), c}));
  ExpectPrintsBack(MakeFormula(K::kImplies, {a, MakeFormula(K::kImplies, {b, c})}));
  ExpectPrintsBack(MakeFormula(K::kUntil, {MakeFormula(K::kUntil, {a, b}), c}));
  ExpectPrintsBack(MakeFormula(K::kRelease, {a, MakeFormula(K::kWeakUntil, {b, c})}, Window{1, 2}));
  ExpectPrintsBack(MakeFormula(K::kNot, {MakeFormula(K::kAnd, {a, b})}));
  ExpectPrintsBack(MakeFormula(K::kAlways, {MakeFormula(K::kUntil, {a, b})}, Window{0, 3}));
  ExpectPrintsBack(
      MakeFormula(K::kUntil, {MakeFormula(K::kImplies, {a, b}), MakeFormula(K::kOr, {b, c})}));
  ExpectPrintsBack(MakeFormula(K::kNot, {MakeFormula(K::kNot, {a})}));
  ExpectPrintsBack(MakeFormula(K::kWeakNext, {MakeConstant(false)}));
}

TEST(Ast, ToStringParenthesisesTermsWhereNeeded) {
  TermPtr p = MakeName("p"), o = MakeName("o"), q = MakeName("q"), c = MakeName("c");
  using K = TermKind;
  ExpectTermPrintsBack(MakeTerm(K::kSub, {q, MakeTerm(K::kSub, {c, MakeNumber(1)})}));
  ExpectTermPrintsBack(MakeTerm(K::kSub, {MakeTerm(K::kSub, {q, c}), MakeNumber(1)}));
  ExpectTermPrintsBack(MakeTerm(K::kDiv, {q, MakeTerm(K::kMul, {c, MakeNumber(2)})}));
  ExpectTermPrintsBack(MakeTerm(K::kMul, {MakeTerm(K::kAdd, {q, c}), MakeTerm(K::kSub, {q, c})}));
  ExpectTermPrintsBack(MakeTerm(K::kNeg, {MakeTerm(K::kAdd, {q, c})}));
  ExpectTermPrintsBack(MakeTerm(K::kNeg, {MakeTerm(K::kNeg, {q})}));
  ExpectTermPrintsBack(MakePow(MakeTerm(K::kNeg, {q}), 2));
  ExpectTermPrintsBack(MakeTerm(K::kNeg, {MakePow(q, 2)}));
  ExpectTermPrintsBack(MakePow(MakePow(q, 2), 3));
  ExpectTermPrintsBack(MakePow(MakeTerm(K::kMul, {q, c}), 2));
  ExpectTermPrintsBack(MakeTerm(K::kMul, {MakeTerm(K::kNeg, {q}), c}));
  ExpectTermPrintsBack(MakeTerm(K::kSub, {q, MakeTerm(K::kNeg, {c})}));
  ExpectTermPrintsBack(MakeIndex(MakeTerm(K::kAdd, {p, o}), 0));
  ExpectTermPrintsBack(MakeIndex(MakeTerm(K::kNeg, {p}), 1));
  ExpectTermPrintsBack(MakeSlice(MakeTerm(K::kDiff, {p}), 0, 1));
  ExpectTermPrintsBack(MakeIndex(MakeSlice(p, 0, 2), 1));
  ExpectTermPrintsBack(MakePow(MakeIndex(p, 1), 2));
  ExpectTermPrintsBack(MakeTerm(K::kDist, {MakeTerm(K::kMul, {p, q}), MakeVector({0.5, -1})}));
  ExpectTermPrintsBack(MakeTerm(K::kSqrt, {MakeTerm(K::kAbs, {MakeTerm(K::kDot, {p, o})})}));
  ExpectTermPrintsBack(MakeTerm(K::kNorm, {MakeTerm(K::kDiff, {MakeTerm(K::kDiv, {p, c})})}));
}

TEST(Ast, ToStringPrintsNumbersSoThatTheyParseBackExactly) {
  for (double x : {0.1, 1.0 / 3, 2.0 / 3 * 1e-9, 123456789.123, 1e300, 1e-300, 0.0, 7.0}) {
    ExpectTermPrintsBack(MakeNumber(x));
  }
  ExpectTermPrintsBack(MakeVector({0.1, -1.0 / 3, 1e-20}));
}

TEST(Ast, ToStringUsesSymbolicOperators) {
  const std::string text =
      ToString(*Parse("not q <= 1 and q >= 0 or c == 2 implies "
                      "next always eventually (q <= 1 until q >= 0)"));
  for (const char* word :
       {"not", "and", "or ", "implies", "next", "always", "eventually", "until"}) {
    EXPECT_EQ(text.find(word), std::string::npos) << word << " in " << text;
  }
  for (const char* symbol : {"!", "&", "|", "->", "X", "G", "F", "U"}) {
    EXPECT_NE(text.find(symbol), std::string::npos) << symbol << " not in " << text;
  }
  EXPECT_EQ(ToString(Comparison::kLess), "<");
  EXPECT_EQ(ToString(Comparison::kLessEqual), "<=");
  EXPECT_EQ(ToString(Comparison::kEqual), "==");
  EXPECT_EQ(ToString(Comparison::kNotEqual), "!=");
  EXPECT_EQ(ToString(Comparison::kGreaterEqual), ">=");
  EXPECT_EQ(ToString(Comparison::kGreater), ">");
}

TEST(Ast, ToStringPrintsBoundedWindows) {
  FormulaPtr a = Atom("q", 1);
  const std::string text = ToString(*MakeFormula(FormulaKind::kEventually, {a}, Window{2, 5}));
  EXPECT_NE(text.find('2'), std::string::npos) << text;
  EXPECT_NE(text.find('5'), std::string::npos) << text;
  ExpectPrintsBack(MakeFormula(FormulaKind::kEventually, {a}, Window{2, 5}));
  ExpectPrintsBack(MakeFormula(FormulaKind::kAlways, {a}, Window{0, 0}));
  ExpectPrintsBack(MakeFormula(FormulaKind::kAlways, {a}, Window{3, 3}));
}

}  // namespace
}  // namespace ltldmp::learn::ltl
