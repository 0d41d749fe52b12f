#pragma once
// The parse tree of a temporal-logic formula, as the parser builds it and before any name is
// bound: terms (numbers, vector literals, signals and constants by name, arithmetic and
// functions) and formulas (comparisons, Boolean connectives, temporal operators with optional
// sample windows). Nodes are immutable and shared; `ToString` prints text that `Parse` turns
// back into an equal tree (`operator==` compares structure and ignores source columns).

#include <climits>
#include <memory>
#include <string>
#include <vector>

namespace ltldmp::learn::ltl {

// ----------------------------------------------------------------------------------------------
// Terms
// ----------------------------------------------------------------------------------------------

enum class TermKind {
  kNumber,  // a scalar literal; value in `numbers[0]`
  kVector,  // a vector literal `[a, b, ...]`; values in `numbers`
  kName,    // a signal or a constant, bound at compile time; `name`
  kIndex,   // `x[k]`: component `first` (0-based) of args[0]
  kSlice,   // `x[a:b]`: components [first, last) of args[0]
  kAdd,     // args[0] + args[1], elementwise, a scalar broadcasts
  kSub,     // args[0] - args[1]
  kMul,     // args[0] * args[1]
  kDiv,     // args[0] / args[1]
  kNeg,     // -args[0]
  kPow,     // args[0] ^ numbers[0], elementwise, constant exponent
  kNorm,    // norm(args[0]): Euclidean norm, a scalar
  kAbs,     // abs(args[0]), elementwise
  kSqrt,    // sqrt(args[0]), elementwise
  kDot,     // dot(args[0], args[1]): a scalar
  kDist,    // dist(args[0], args[1]) = norm(args[0] - args[1])
  kDiff,    // d(args[0]): x_t - x_{t-1} per sample, zero at t = 0
};

struct Term;
using TermPtr = std::shared_ptr<const Term>;

struct Term {
  TermKind kind = TermKind::kNumber;
  std::vector<double> numbers;  // kNumber, kVector: the literal; kPow: the exponent
  std::string name;             // kName
  int first = 0;                // kIndex: the component; kSlice: first component
  int last = 0;                 // kSlice: one past the last component
  std::vector<TermPtr> args;
  int column = 0;  // 0-based column of the term in the source text (for error messages)
};

// ----------------------------------------------------------------------------------------------
// Formulas
// ----------------------------------------------------------------------------------------------

enum class Comparison { kLess, kLessEqual, kEqual, kNotEqual, kGreaterEqual, kGreater };

// A window of sample offsets [lo, hi] relative to the evaluation index; `hi == kUnbounded`
// means "to the end of the trace". Unbounded operators have the window [0, kUnbounded].
struct Window {
  static constexpr int kUnbounded = INT_MAX;
  int lo = 0;
  int hi = kUnbounded;
  bool bounded() const { return hi != kUnbounded || lo != 0; }
  bool operator==(const Window& other) const { return lo == other.lo && hi == other.hi; }
};

enum class FormulaKind {
  kTrue,
  kFalse,
  kCompare,     // lhs `comparison` rhs
  kNot,         // !args[0]
  kAnd,         // args[0] & args[1] & ... (n-ary, n >= 2)
  kOr,          // args[0] | args[1] | ... (n-ary, n >= 2)
  kImplies,     // args[0] -> args[1]
  kNext,        // X args[0] (strong next: false at the last sample)
  kWeakNext,    // WX args[0] (true at the last sample)
  kAlways,      // G[window] args[0]
  kEventually,  // F[window] args[0]
  kUntil,       // args[0] U[window] args[1] (strong until)
  kWeakUntil,   // args[0] W args[1] = (args[0] U args[1]) | G args[0]
  kRelease,     // args[0] R[window] args[1]
};

struct Formula;
using FormulaPtr = std::shared_ptr<const Formula>;

struct Formula {
  FormulaKind kind = FormulaKind::kTrue;
  Comparison comparison = Comparison::kLessEqual;  // kCompare
  TermPtr lhs, rhs;                                // kCompare
  Window window;                                   // kAlways, kEventually, kUntil, kRelease
  std::vector<FormulaPtr> args;
  int column = 0;  // 0-based column in the source text
};

// ----------------------------------------------------------------------------------------------
// Building trees (used by the parser, by tests and by code that writes specifications).
// ----------------------------------------------------------------------------------------------

TermPtr MakeNumber(double value, int column = 0);
TermPtr MakeVector(std::vector<double> values, int column = 0);
TermPtr MakeName(std::string name, int column = 0);
TermPtr MakeIndex(TermPtr x, int component, int column = 0);
TermPtr MakeSlice(TermPtr x, int first, int last, int column = 0);
TermPtr MakePow(TermPtr x, double exponent, int column = 0);
// kAdd, kSub, kMul, kDiv, kDot, kDist: two args; kNeg, kNorm, kAbs, kSqrt, kDiff: one.
TermPtr MakeTerm(TermKind kind, std::vector<TermPtr> args, int column = 0);

FormulaPtr MakeConstant(bool value, int column = 0);
FormulaPtr MakeCompare(TermPtr lhs, Comparison comparison, TermPtr rhs, int column = 0);
// kNot, kNext, kWeakNext, kAlways, kEventually: one arg; kImplies, kUntil, kWeakUntil,
// kRelease: two; kAnd, kOr: two or more. `window` is used by kAlways, kEventually, kUntil,
// kRelease only.
FormulaPtr MakeFormula(FormulaKind kind, std::vector<FormulaPtr> args, Window window = {},
                       int column = 0);

// ----------------------------------------------------------------------------------------------
// Printing and comparing.
// ----------------------------------------------------------------------------------------------

// Text in the parser's syntax (symbolic operators, minimal parentheses that keep the tree).
std::string ToString(const Term& term);
std::string ToString(const Formula& formula);
std::string ToString(Comparison comparison);

// Structural equality; source columns are ignored, numbers compare exactly.
bool operator==(const Term& a, const Term& b);
bool operator==(const Formula& a, const Formula& b);
inline bool operator!=(const Term& a, const Term& b) { return !(a == b); }
inline bool operator!=(const Formula& a, const Formula& b) { return !(a == b); }

// Number of formula nodes (terms not counted) and the deepest nesting of formula nodes.
int FormulaSize(const Formula& formula);
int FormulaDepth(const Formula& formula);

}  // namespace ltldmp::learn::ltl
