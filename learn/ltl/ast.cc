#include "learn/ltl/ast.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "base/format_number.h"
#include "base/input_error.h"
#include "base/parse_number.h"

namespace ltldmp::learn::ltl {
namespace {

int TermArity(TermKind kind) {
  switch (kind) {
    case TermKind::kNumber:
    case TermKind::kVector:
    case TermKind::kName:
      return 0;
    case TermKind::kIndex:
    case TermKind::kSlice:
    case TermKind::kNeg:
    case TermKind::kPow:
    case TermKind::kNorm:
    case TermKind::kAbs:
    case TermKind::kSqrt:
    case TermKind::kDiff:
      return 1;
    case TermKind::kAdd:
    case TermKind::kSub:
    case TermKind::kMul:
    case TermKind::kDiv:
    case TermKind::kDot:
    case TermKind::kDist:
      return 2;
  }
  return -1;
}

void CheckWindow(const Window& window) {
  const bool unbounded = window.lo == 0 && window.hi == Window::kUnbounded;
  const bool bounded = window.lo >= 0 && window.hi != Window::kUnbounded && window.lo <= window.hi;
  if (!unbounded && !bounded) {
    throw base::InputError("window [" + std::to_string(window.lo) + ", " +
                           std::to_string(window.hi) +
                           "]: expected 0 <= lo <= hi < infinity, or the unbounded window");
  }
}

// The fewest %g digits that read back as exactly `value`, locale-free (the parser reads '.'
// whatever the locale; "1e+02", not "100", as printf's %g writes it).
std::string FormatNumber(double value) {
  if (!std::isfinite(value)) throw base::InputError("formula numbers must be finite");
  std::string text;
  for (int digits = 1; digits <= base::kMaxFormatDigits; ++digits) {
    text = base::FormatSignificant(value, digits);
    double parsed = 0;
    if (base::ParseFiniteNumber(text, &parsed).empty() && parsed == value) break;
  }
  return text;
}

// Binding strength of printed terms; a child printed below its required level gets
// parentheses. Negative literals bind like unary minus (the parser folds `-2` into a literal).
enum TermLevel { kSum = 1, kProduct = 2, kUnary = 3, kPower = 4, kPostfix = 5, kAtom = 6 };

int Level(const Term& term) {
  switch (term.kind) {
    case TermKind::kNumber:
      return std::signbit(term.numbers[0]) ? kUnary : kAtom;
    case TermKind::kAdd:
    case TermKind::kSub:
      return kSum;
    case TermKind::kMul:
    case TermKind::kDiv:
      return kProduct;
    case TermKind::kNeg:
      return kUnary;
    case TermKind::kPow:
      return kPower;
    case TermKind::kIndex:
    case TermKind::kSlice:
      return kPostfix;
    default:
      return kAtom;
  }
}

void Print(const Term& term, std::string* out);

void PrintAtLeast(const Term& term, int level, std::string* out) {
  if (Level(term) < level) {
    out->push_back('(');
    Print(term, out);
    out->push_back(')');
  } else {
    Print(term, out);
  }
}

void PrintCall(const char* name, const Term& term, std::string* out) {
  *out += name;
  out->push_back('(');
  for (size_t i = 0; i < term.args.size(); ++i) {
    if (i > 0) *out += ", ";
    Print(*term.args[i], out);
  }
  out->push_back(')');
}

void Print(const Term& term, std::string* out) {
  switch (term.kind) {
    case TermKind::kNumber:
      *out += FormatNumber(term.numbers[0]);
      return;
    case TermKind::kVector:
      out->push_back('[');
      for (size_t i = 0; i < term.numbers.size(); ++i) {
        if (i > 0) *out += ", ";
        *out += FormatNumber(term.numbers[i]);
      }
      out->push_back(']');
      return;
    case TermKind::kName:
      *out += term.name;
      return;
    case TermKind::kIndex:
      PrintAtLeast(*term.args[0], kPostfix, out);
      *out += "[" + std::to_string(term.first) + "]";
      return;
    case TermKind::kSlice:
      PrintAtLeast(*term.args[0], kPostfix, out);
      *out += "[" + std::to_string(term.first) + ":" + std::to_string(term.last) + "]";
      return;
    case TermKind::kAdd:
    case TermKind::kSub:
    case TermKind::kMul:
    case TermKind::kDiv: {
      const bool sum = term.kind == TermKind::kAdd || term.kind == TermKind::kSub;
      const int level = sum ? kSum : kProduct;
      static const char* const kSymbols[] = {" + ", " - ", " * ", " / "};
      PrintAtLeast(*term.args[0], level, out);
      *out += kSymbols[static_cast<int>(term.kind) - static_cast<int>(TermKind::kAdd)];
      // Left associative: an equal-level right operand needs parentheses.
      PrintAtLeast(*term.args[1], level + 1, out);
      return;
    }
    case TermKind::kNeg:
      out->push_back('-');
      // `- -x`, not `-(-x)`: a chain of negations stays as shallow for the parser as it was.
      if (term.args[0]->kind == TermKind::kNeg) {
        out->push_back(' ');
        Print(*term.args[0], out);
        return;
      }
      // `-(2)` keeps a negated literal apart from the literal -2; `-(-x)` avoids `--x`.
      if (term.args[0]->kind == TermKind::kNumber || Level(*term.args[0]) < kPower) {
        out->push_back('(');
        Print(*term.args[0], out);
        out->push_back(')');
      } else {
        Print(*term.args[0], out);
      }
      return;
    case TermKind::kPow:
      PrintAtLeast(*term.args[0], kPostfix, out);
      *out += "^" + FormatNumber(term.numbers[0]);
      return;
    case TermKind::kNorm:
      return PrintCall("norm", term, out);
    case TermKind::kAbs:
      return PrintCall("abs", term, out);
    case TermKind::kSqrt:
      return PrintCall("sqrt", term, out);
    case TermKind::kDot:
      return PrintCall("dot", term, out);
    case TermKind::kDist:
      return PrintCall("dist", term, out);
    case TermKind::kDiff:
      return PrintCall("d", term, out);
  }
}

// Binding strength of printed formulas (higher binds tighter).
enum FormulaLevel { kImplication = 1, kDisjunction = 2, kConjunction = 3, kBinaryTemporal = 4,
                    kPrefix = 5, kPrimary = 6 };

int Level(const Formula& formula) {
  switch (formula.kind) {
    case FormulaKind::kImplies:
      return kImplication;
    case FormulaKind::kOr:
      return kDisjunction;
    case FormulaKind::kAnd:
      return kConjunction;
    case FormulaKind::kUntil:
    case FormulaKind::kWeakUntil:
    case FormulaKind::kRelease:
      return kBinaryTemporal;
    case FormulaKind::kNot:
    case FormulaKind::kNext:
    case FormulaKind::kWeakNext:
    case FormulaKind::kAlways:
    case FormulaKind::kEventually:
      return kPrefix;
    default:
      return kPrimary;
  }
}

std::string WindowText(const Window& window) {
  if (!window.bounded()) return "";
  return "[" + std::to_string(window.lo) + "," + std::to_string(window.hi) + "]";
}

void Print(const Formula& formula, std::string* out);

void PrintAtLeast(const Formula& formula, int level, std::string* out) {
  if (Level(formula) < level) {
    out->push_back('(');
    Print(formula, out);
    out->push_back(')');
  } else {
    Print(formula, out);
  }
}

void Print(const Formula& formula, std::string* out) {
  switch (formula.kind) {
    case FormulaKind::kTrue:
      *out += "true";
      return;
    case FormulaKind::kFalse:
      *out += "false";
      return;
    case FormulaKind::kCompare:
      Print(*formula.lhs, out);
      *out += " " + ToString(formula.comparison) + " ";
      Print(*formula.rhs, out);
      return;
    case FormulaKind::kNot:
    case FormulaKind::kNext:
    case FormulaKind::kWeakNext:
    case FormulaKind::kAlways:
    case FormulaKind::kEventually: {
      const char* symbol = formula.kind == FormulaKind::kNot        ? "!"
                           : formula.kind == FormulaKind::kNext     ? "X"
                           : formula.kind == FormulaKind::kWeakNext ? "WX"
                           : formula.kind == FormulaKind::kAlways   ? "G"
                                                                    : "F";
      *out += symbol;
      if (formula.kind == FormulaKind::kAlways || formula.kind == FormulaKind::kEventually) {
        *out += WindowText(formula.window);
      }
      // `G(p <= 1)` reads better than `G p <= 1`; both parse to the same tree.
      const Formula& arg = *formula.args[0];
      const bool bare = Level(arg) == kPrefix || arg.kind == FormulaKind::kTrue ||
                        arg.kind == FormulaKind::kFalse;
      if (bare) {
        // X, WX, G and F are words: keep them apart from a following word.
        if (formula.kind != FormulaKind::kNot) out->push_back(' ');
        Print(arg, out);
      } else {
        out->push_back('(');
        Print(arg, out);
        out->push_back(')');
      }
      return;
    }
    case FormulaKind::kAnd:
    case FormulaKind::kOr: {
      const bool conjunction = formula.kind == FormulaKind::kAnd;
      const int level = conjunction ? kConjunction : kDisjunction;
      for (size_t i = 0; i < formula.args.size(); ++i) {
        if (i > 0) *out += conjunction ? " & " : " | ";
        // A nested chain of the same connective is a separate node: keep its parentheses.
        PrintAtLeast(*formula.args[i], level + 1, out);
      }
      return;
    }
    case FormulaKind::kImplies:
      PrintAtLeast(*formula.args[0], kImplication + 1, out);
      *out += " -> ";
      PrintAtLeast(*formula.args[1], kImplication, out);
      return;
    case FormulaKind::kUntil:
    case FormulaKind::kWeakUntil:
    case FormulaKind::kRelease: {
      const char* symbol = formula.kind == FormulaKind::kUntil       ? " U"
                           : formula.kind == FormulaKind::kWeakUntil ? " W"
                                                                     : " R";
      // Comparisons as operands are parenthesised for the reader: `(q <= 1) U (q >= 2)`.
      auto operand = [&](const Formula& arg, int level) {
        PrintAtLeast(arg, arg.kind == FormulaKind::kCompare ? kPrimary + 1 : level, out);
      };
      operand(*formula.args[0], kPrefix);
      *out += symbol + WindowText(formula.window) + " ";
      operand(*formula.args[1], kBinaryTemporal);
      return;
    }
  }
}

}  // namespace

TermPtr MakeNumber(double value, int column) {
  auto term = std::make_shared<Term>();
  term->kind = TermKind::kNumber;
  term->numbers = {value};
  term->column = column;
  return term;
}

TermPtr MakeVector(std::vector<double> values, int column) {
  if (values.empty()) throw base::InputError("a vector literal needs at least one value");
  auto term = std::make_shared<Term>();
  term->kind = TermKind::kVector;
  term->numbers = std::move(values);
  term->column = column;
  return term;
}

TermPtr MakeName(std::string name, int column) {
  if (name.empty()) throw base::InputError("a name must not be empty");
  auto term = std::make_shared<Term>();
  term->kind = TermKind::kName;
  term->name = std::move(name);
  term->column = column;
  return term;
}

TermPtr MakeIndex(TermPtr x, int component, int column) {
  if (component < 0) throw base::InputError("an index must not be negative");
  auto term = std::make_shared<Term>();
  term->kind = TermKind::kIndex;
  term->first = component;
  term->last = component + 1;
  term->args = {std::move(x)};
  term->column = column;
  return term;
}

TermPtr MakeSlice(TermPtr x, int first, int last, int column) {
  if (first < 0 || last <= first) {
    throw base::InputError("slice [" + std::to_string(first) + ":" + std::to_string(last) +
                           "]: expected 0 <= first < last");
  }
  auto term = std::make_shared<Term>();
  term->kind = TermKind::kSlice;
  term->first = first;
  term->last = last;
  term->args = {std::move(x)};
  term->column = column;
  return term;
}

TermPtr MakePow(TermPtr x, double exponent, int column) {
  auto term = std::make_shared<Term>();
  term->kind = TermKind::kPow;
  term->numbers = {exponent};
  term->args = {std::move(x)};
  term->column = column;
  return term;
}

TermPtr MakeTerm(TermKind kind, std::vector<TermPtr> args, int column) {
  const int arity = TermArity(kind);
  if (arity == 0 || kind == TermKind::kIndex || kind == TermKind::kSlice ||
      kind == TermKind::kPow) {
    throw base::InputError("MakeTerm: use the dedicated Make function for this kind");
  }
  if (static_cast<int>(args.size()) != arity) {
    throw base::InputError("MakeTerm: expected " + std::to_string(arity) + " arguments, got " +
                           std::to_string(args.size()));
  }
  for (const TermPtr& arg : args) {
    if (!arg) throw base::InputError("MakeTerm: null argument");
  }
  auto term = std::make_shared<Term>();
  term->kind = kind;
  term->args = std::move(args);
  term->column = column;
  return term;
}

FormulaPtr MakeConstant(bool value, int column) {
  auto formula = std::make_shared<Formula>();
  formula->kind = value ? FormulaKind::kTrue : FormulaKind::kFalse;
  formula->column = column;
  return formula;
}

FormulaPtr MakeCompare(TermPtr lhs, Comparison comparison, TermPtr rhs, int column) {
  if (!lhs || !rhs) throw base::InputError("MakeCompare: null term");
  auto formula = std::make_shared<Formula>();
  formula->kind = FormulaKind::kCompare;
  formula->comparison = comparison;
  formula->lhs = std::move(lhs);
  formula->rhs = std::move(rhs);
  formula->column = column;
  return formula;
}

FormulaPtr MakeFormula(FormulaKind kind, std::vector<FormulaPtr> args, Window window,
                       int column) {
  size_t min_args = 1, max_args = 1;
  switch (kind) {
    case FormulaKind::kTrue:
    case FormulaKind::kFalse:
    case FormulaKind::kCompare:
      throw base::InputError("MakeFormula: use MakeConstant or MakeCompare for this kind");
    case FormulaKind::kAnd:
    case FormulaKind::kOr:
      min_args = 2;
      max_args = SIZE_MAX;
      break;
    case FormulaKind::kImplies:
    case FormulaKind::kUntil:
    case FormulaKind::kWeakUntil:
    case FormulaKind::kRelease:
      min_args = max_args = 2;
      break;
    default:
      break;
  }
  if (args.size() < min_args || args.size() > max_args) {
    throw base::InputError("MakeFormula: wrong number of arguments (" +
                           std::to_string(args.size()) + ")");
  }
  for (const FormulaPtr& arg : args) {
    if (!arg) throw base::InputError("MakeFormula: null argument");
  }
  const bool windowed = kind == FormulaKind::kAlways || kind == FormulaKind::kEventually ||
                        kind == FormulaKind::kUntil || kind == FormulaKind::kRelease;
  if (windowed) {
    CheckWindow(window);
  } else if (window.bounded()) {
    throw base::InputError("MakeFormula: only G, F, U and R take a window");
  }
  auto formula = std::make_shared<Formula>();
  formula->kind = kind;
  formula->args = std::move(args);
  formula->window = windowed ? window : Window{};
  formula->column = column;
  return formula;
}

std::string ToString(Comparison comparison) {
  switch (comparison) {
    case Comparison::kLess:
      return "<";
    case Comparison::kLessEqual:
      return "<=";
    case Comparison::kEqual:
      return "==";
    case Comparison::kNotEqual:
      return "!=";
    case Comparison::kGreaterEqual:
      return ">=";
    case Comparison::kGreater:
      return ">";
  }
  return "?";
}

std::string ToString(const Term& term) {
  std::string out;
  Print(term, &out);
  return out;
}

std::string ToString(const Formula& formula) {
  std::string out;
  Print(formula, &out);
  return out;
}

bool operator==(const Term& a, const Term& b) {
  if (a.kind != b.kind || a.numbers != b.numbers || a.name != b.name || a.first != b.first ||
      a.last != b.last || a.args.size() != b.args.size()) {
    return false;
  }
  for (size_t i = 0; i < a.args.size(); ++i) {
    if (!(*a.args[i] == *b.args[i])) return false;
  }
  return true;
}

bool operator==(const Formula& a, const Formula& b) {
  if (a.kind != b.kind || !(a.window == b.window) || a.args.size() != b.args.size()) {
    return false;
  }
  if (a.kind == FormulaKind::kCompare &&
      (a.comparison != b.comparison || !(*a.lhs == *b.lhs) || !(*a.rhs == *b.rhs))) {
    return false;
  }
  for (size_t i = 0; i < a.args.size(); ++i) {
    if (!(*a.args[i] == *b.args[i])) return false;
  }
  return true;
}

int FormulaSize(const Formula& formula) {
  int size = 1;
  for (const FormulaPtr& arg : formula.args) size += FormulaSize(*arg);
  return size;
}

int FormulaDepth(const Formula& formula) {
  int depth = 0;
  for (const FormulaPtr& arg : formula.args) depth = std::max(depth, FormulaDepth(*arg));
  return depth + 1;
}

}  // namespace ltldmp::learn::ltl
