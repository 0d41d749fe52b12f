#include "tests/learn/ltl/random_formula.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <utility>

namespace ltldmp::learn::ltl::test_support {
namespace {

[[noreturn]] void Die(const std::string& message) {
  std::cerr << "random_formula: " << message << "\n";
  std::abort();
}

}  // namespace

Signature TestSignature() {
  Signature signature;
  signature.AddSignal("p", 2);
  signature.AddSignal("q", 1);
  signature.AddConstant("o", 2);
  signature.AddConstant("c", 1);
  return signature;
}

int TermDim(const Term& term) {
  switch (term.kind) {
    case TermKind::kNumber:
      return 1;
    case TermKind::kVector:
      return static_cast<int>(term.numbers.size());
    case TermKind::kName:
      if (term.name == "p" || term.name == "o") return 2;
      if (term.name == "q" || term.name == "c") return 1;
      Die("unknown name " + term.name);
    case TermKind::kIndex:
      return 1;
    case TermKind::kSlice:
      return term.last - term.first;
    case TermKind::kAdd:
    case TermKind::kSub:
    case TermKind::kMul:
    case TermKind::kDiv:
      return std::max(TermDim(*term.args[0]), TermDim(*term.args[1]));
    case TermKind::kNeg:
    case TermKind::kPow:
    case TermKind::kAbs:
    case TermKind::kSqrt:
    case TermKind::kDiff:
      return TermDim(*term.args[0]);
    case TermKind::kNorm:
    case TermKind::kDot:
    case TermKind::kDist:
      return 1;
  }
  Die("bad term kind");
}

RandomFormulaGenerator::RandomFormulaGenerator(std::uint64_t seed, RandomFormulaOptions options)
    : options_(options), rng_(seed) {}

int RandomFormulaGenerator::UniformInt(int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng_);
}

double RandomFormulaGenerator::Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng_);
}

bool RandomFormulaGenerator::Chance(double probability) { return Uniform(0, 1) < probability; }

double RandomFormulaGenerator::GridValue() {
  for (;;) {
    const double value = 0.25 * UniformInt(-4, 4);
    if (!(options_.smooth && value == 0)) return value;
  }
}

double RandomFormulaGenerator::LiteralNumber() {
  if (options_.exotic_numbers && Chance(0.3)) {
    switch (UniformInt(0, 4)) {
      case 0:
        return Uniform(0, 10);  // 17 significant digits
      case 1:
        return 0.1 * UniformInt(1, 9);  // not exact in binary
      case 2:
        return std::ldexp(Uniform(1, 2), UniformInt(-40, -10));  // tiny
      case 3:
        return std::ldexp(Uniform(1, 2), UniformInt(20, 60));  // huge
      default:
        return static_cast<double>(UniformInt(0, 1000000));  // an integer
    }
  }
  static constexpr double kValues[] = {0, 0.25, 0.5, 0.75, 1, 1.5, 2};
  for (;;) {
    const double value = kValues[UniformInt(0, 6)];
    if (!(options_.smooth && value == 0)) return value;
  }
}

Window RandomFormulaGenerator::RandomWindow() {
  Window window;
  window.lo = UniformInt(0, 3);
  window.hi = Chance(0.2) ? window.lo + UniformInt(5, 14) : window.lo + UniformInt(0, 4);
  return window;
}

TermPtr RandomFormulaGenerator::Leaf(int dim) {
  if (dim == 1) {
    const int pick = UniformInt(0, 99);
    if (pick < 35) return MakeName("q");
    if (pick < 55) return MakeName("c");
    if (pick < 80) return MakeNumber(LiteralNumber());
    if (pick < 90) return MakeIndex(MakeName("p"), UniformInt(0, 1));
    return MakeIndex(MakeName("o"), UniformInt(0, 1));
  }
  if (dim != 2) Die("Leaf: dim must be 1 or 2");
  const int pick = UniformInt(0, 99);
  if (pick < 45) return MakeName("p");
  if (pick < 75) return MakeName("o");
  std::vector<double> values(2);
  for (double& v : values) {
    v = (options_.exotic_numbers && Chance(0.3)) ? Uniform(-5, 5) : GridValue();
  }
  return MakeVector(values);
}

TermPtr RandomFormulaGenerator::SafeDenominator(int dim, int depth) {
  // Bounded away from zero: a literal in {0.5, 2, 4}, or abs(x) + 0.5.
  if (depth <= 0 || Chance(0.5)) {
    static constexpr double kValues[] = {0.5, 2, 4};
    return MakeNumber(kValues[UniformInt(0, 2)]);
  }
  const int arg_dim = (dim == 2 && Chance(0.5)) ? 2 : 1;
  return MakeTerm(
      TermKind::kAdd,
      {MakeTerm(TermKind::kAbs, {TermImpl(arg_dim, depth - 1, false, false)}), MakeNumber(0.5)});
}

TermPtr RandomFormulaGenerator::OtherThan(const TermPtr& avoid, int dim, int depth,
                                          bool under_nonsmooth) {
  for (int attempt = 0;; ++attempt) {
    TermPtr term = TermImpl(dim, depth, under_nonsmooth, true);
    if (!options_.smooth || *term != *avoid) return term;
    if (attempt > 100) Die("OtherThan: cannot find a different term");
  }
}

TermPtr RandomFormulaGenerator::Term(int dim, int depth) {
  return TermImpl(dim, depth, false, true);
}

TermPtr RandomFormulaGenerator::TermImpl(int dim, int depth, bool under_nonsmooth, bool allow_pow) {
  if (dim != 1 && dim != 2) Die("Term: dim must be 1 or 2");
  if (depth <= 0 || Chance(0.35)) return Leaf(dim);
  std::vector<TermKind> kinds = {TermKind::kAdd, TermKind::kSub, TermKind::kMul, TermKind::kDiv,
                                 TermKind::kNeg, TermKind::kAbs, TermKind::kSqrt};
  if (allow_pow) kinds.push_back(TermKind::kPow);
  if (!(options_.smooth && under_nonsmooth)) kinds.push_back(TermKind::kDiff);
  if (dim == 1) {
    kinds.insert(kinds.end(), {TermKind::kNorm, TermKind::kDot, TermKind::kDist, TermKind::kIndex,
                               TermKind::kSlice});
  } else if (!options_.smooth) {
    kinds.push_back(TermKind::kSlice);  // the full slice x[0:2] (can equal x: not smooth)
  }
  const TermKind kind = kinds[UniformInt(0, static_cast<int>(kinds.size()) - 1)];
  const int sub = depth - 1;
  switch (kind) {
    case TermKind::kAdd:
    case TermKind::kSub:
    case TermKind::kMul: {
      int lhs_dim = dim, rhs_dim = dim;
      if (dim == 2) {
        const int pick = UniformInt(0, 3);
        if (pick == 2) lhs_dim = 1;
        if (pick == 3) rhs_dim = 1;  // a scalar broadcasts on either side
      }
      TermPtr lhs = TermImpl(lhs_dim, sub, under_nonsmooth, allow_pow);
      TermPtr rhs = kind == TermKind::kSub ? OtherThan(lhs, rhs_dim, sub, under_nonsmooth)
                                           : TermImpl(rhs_dim, sub, under_nonsmooth, allow_pow);
      return MakeTerm(kind, {lhs, rhs});
    }
    case TermKind::kDiv: {
      TermPtr num = TermImpl(dim, sub, under_nonsmooth, allow_pow);
      return MakeTerm(kind, {num, SafeDenominator(dim, sub)});
    }
    case TermKind::kNeg:
    case TermKind::kAbs:
      return MakeTerm(kind, {TermImpl(dim, sub, under_nonsmooth, allow_pow)});
    case TermKind::kDiff:
      return MakeTerm(kind, {TermImpl(dim, sub, under_nonsmooth, allow_pow)});
    case TermKind::kSqrt: {
      TermPtr inner = MakeTerm(TermKind::kAbs, {TermImpl(dim, sub, under_nonsmooth, allow_pow)});
      if (options_.smooth) inner = MakeTerm(TermKind::kAdd, {inner, MakeNumber(0.25)});
      return MakeTerm(kind, {inner});
    }
    case TermKind::kPow:
      return MakePow(TermImpl(dim, sub, under_nonsmooth, false), UniformInt(1, 3));
    case TermKind::kNorm:
      return MakeTerm(kind, {TermImpl(Chance(0.75) ? 2 : 1, sub, true, allow_pow)});
    case TermKind::kDot: {
      const int arg_dim = Chance(0.75) ? 2 : 1;
      return MakeTerm(kind, {TermImpl(arg_dim, sub, under_nonsmooth, allow_pow),
                             TermImpl(arg_dim, sub, under_nonsmooth, allow_pow)});
    }
    case TermKind::kDist: {
      const int arg_dim = Chance(0.75) ? 2 : 1;
      TermPtr lhs = TermImpl(arg_dim, sub, true, allow_pow);
      return MakeTerm(kind, {lhs, OtherThan(lhs, arg_dim, sub, true)});
    }
    case TermKind::kIndex:
      return MakeIndex(TermImpl(2, sub, under_nonsmooth, allow_pow), UniformInt(0, 1));
    case TermKind::kSlice:
      if (dim == 1) {
        const int first = UniformInt(0, 1);
        return MakeSlice(TermImpl(2, sub, under_nonsmooth, allow_pow), first, first + 1);
      }
      return MakeSlice(TermImpl(2, sub, under_nonsmooth, allow_pow), 0, 2);
    default:
      Die("TermImpl: unexpected kind");
  }
}

TermPtr RandomFormulaGenerator::SimpleScalarTerm(int depth) {
  const int pick = UniformInt(0, 99);
  if (depth <= 0 || pick < 50) return MakeName("q");
  if (pick < 65) return MakeTerm(TermKind::kDiff, {MakeName("q")});
  if (pick < 75) return MakeTerm(TermKind::kNeg, {SimpleScalarTerm(depth - 1)});
  if (pick < 85) return MakeTerm(TermKind::kAbs, {SimpleScalarTerm(depth - 1)});
  return MakeTerm(TermKind::kAdd, {SimpleScalarTerm(depth - 1), MakeNumber(LiteralNumber())});
}

FormulaPtr RandomFormulaGenerator::SimpleScalarAtom() {
  if (Chance(0.08)) return MakeConstant(Chance(0.5));
  const auto comparison = static_cast<Comparison>(UniformInt(0, 5));
  TermPtr term = SimpleScalarTerm(2);
  const double value = GridValue();
  TermPtr number = value < 0 ? MakeTerm(TermKind::kNeg, {MakeNumber(-value)}) : MakeNumber(value);
  if (Chance(0.5)) return MakeCompare(term, comparison, number);
  return MakeCompare(number, comparison, term);
}

FormulaPtr RandomFormulaGenerator::Atom() {
  if (options_.scalar_atoms_only) return SimpleScalarAtom();
  if (Chance(0.08)) return MakeConstant(Chance(0.5));
  const auto comparison = static_cast<Comparison>(UniformInt(0, 5));
  const int dim = Chance(0.35) ? 2 : 1;
  TermPtr lhs = Term(dim, UniformInt(0, options_.max_term_depth));
  TermPtr rhs;
  if (Chance(0.4)) {
    rhs = Leaf(dim);
    if (options_.smooth && *rhs == *lhs) rhs = OtherThan(lhs, dim, 1, false);
  } else {
    rhs = OtherThan(lhs, dim, UniformInt(0, options_.max_term_depth), false);
  }
  return MakeCompare(lhs, comparison, rhs);
}

FormulaPtr RandomFormulaGenerator::Formula() { return FormulaAt(options_.max_depth); }

FormulaPtr RandomFormulaGenerator::FormulaAt(int depth_left) {
  if (depth_left <= 1 || Chance(options_.leaf_probability)) return Atom();
  const int sub = depth_left - 1;
  static constexpr FormulaKind kKinds[] = {
      FormulaKind::kNot,   FormulaKind::kAnd,       FormulaKind::kOr,     FormulaKind::kImplies,
      FormulaKind::kNext,  FormulaKind::kWeakNext,  FormulaKind::kAlways, FormulaKind::kEventually,
      FormulaKind::kUntil, FormulaKind::kWeakUntil, FormulaKind::kRelease};
  const FormulaKind kind = kKinds[UniformInt(0, 10)];
  switch (kind) {
    case FormulaKind::kNot:
    case FormulaKind::kNext:
    case FormulaKind::kWeakNext:
      return MakeFormula(kind, {FormulaAt(sub)});
    case FormulaKind::kAnd:
    case FormulaKind::kOr: {
      std::vector<FormulaPtr> args(UniformInt(2, 4));
      for (auto& arg : args) arg = FormulaAt(sub);
      return MakeFormula(kind, std::move(args));
    }
    case FormulaKind::kImplies:
    case FormulaKind::kWeakUntil:
      return MakeFormula(kind, {FormulaAt(sub), FormulaAt(sub)});
    case FormulaKind::kAlways:
    case FormulaKind::kEventually: {
      const Window window = Chance(0.5) ? RandomWindow() : Window{};
      return MakeFormula(kind, {FormulaAt(sub)}, window);
    }
    case FormulaKind::kUntil:
    case FormulaKind::kRelease: {
      const Window window = Chance(0.5) ? RandomWindow() : Window{};
      FormulaPtr lhs = FormulaAt(sub);
      return MakeFormula(kind, {lhs, FormulaAt(sub)}, window);
    }
    default:
      Die("FormulaAt: unexpected kind");
  }
}

int RandomFormulaGenerator::RandomLength() { return UniformInt(1, 12); }

Trace RandomFormulaGenerator::RandomTrace(int length, bool continuous) {
  auto value = [&] { return continuous ? Uniform(-1, 1) : 0.25 * UniformInt(-4, 4); };
  Trace trace;
  for (int dim : {2, 1}) {
    Trace::Matrix signal(length, dim);
    for (int t = 0; t < length; ++t) {
      for (int k = 0; k < dim; ++k) signal(t, k) = value();
    }
    trace.signals.push_back(signal);
  }
  for (int dim : {2, 1}) {
    Trace::Vector constant(dim);
    for (int k = 0; k < dim; ++k) constant(k) = value();
    trace.constants.push_back(constant);
  }
  return trace;
}

int NumTraceEntries(const Trace& trace) {
  int n = 0;
  for (const auto& s : trace.signals) n += static_cast<int>(s.size());
  for (const auto& c : trace.constants) n += static_cast<int>(c.size());
  return n;
}

namespace {

// Locates entry k: (is_signal, slot, row, col).
struct EntryRef {
  bool is_signal;
  int slot, row, col;
};

EntryRef Locate(const Trace& trace, int k) {
  for (int s = 0; s < static_cast<int>(trace.signals.size()); ++s) {
    const auto& m = trace.signals[s];
    if (k < m.size())
      return {true, s, static_cast<int>(k / m.cols()), static_cast<int>(k % m.cols())};
    k -= static_cast<int>(m.size());
  }
  for (int s = 0; s < static_cast<int>(trace.constants.size()); ++s) {
    const auto& v = trace.constants[s];
    if (k < v.size()) return {false, s, k, 0};
    k -= static_cast<int>(v.size());
  }
  Die("TraceEntry: index out of range");
}

}  // namespace

double& TraceEntry(Trace& trace, int k) {
  const EntryRef ref = Locate(trace, k);
  if (ref.is_signal) return trace.signals[ref.slot](ref.row, ref.col);
  return trace.constants[ref.slot](ref.row);
}

double TraceEntry(const Trace& trace, int k) {
  const EntryRef ref = Locate(trace, k);
  if (ref.is_signal) return trace.signals[ref.slot](ref.row, ref.col);
  return trace.constants[ref.slot](ref.row);
}

std::string TraceEntryName(const Signature& signature, const Trace& trace, int k) {
  const EntryRef ref = Locate(trace, k);
  std::ostringstream out;
  if (ref.is_signal) {
    out << "signal " << signature.signals()[ref.slot].name << " sample " << ref.row << " component "
        << ref.col;
  } else {
    out << "constant " << signature.constants()[ref.slot].name << " component " << ref.row;
  }
  return out.str();
}

std::string TraceToString(const Trace& trace) {
  std::ostringstream out;
  out.precision(17);
  for (size_t s = 0; s < trace.signals.size(); ++s) {
    out << "signal " << s << " (" << trace.signals[s].rows() << " x " << trace.signals[s].cols()
        << "): ";
    for (int t = 0; t < trace.signals[s].rows(); ++t) {
      out << (t ? " | " : "");
      for (int c = 0; c < trace.signals[s].cols(); ++c)
        out << (c ? "," : "") << trace.signals[s](t, c);
    }
    out << "\n";
  }
  for (size_t s = 0; s < trace.constants.size(); ++s) {
    out << "constant " << s << ": ";
    for (int c = 0; c < trace.constants[s].size(); ++c)
      out << (c ? "," : "") << trace.constants[s](c);
    out << "\n";
  }
  return out.str();
}

}  // namespace ltldmp::learn::ltl::test_support
