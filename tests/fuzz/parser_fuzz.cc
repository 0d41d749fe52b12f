// libFuzzer target for the temporal-logic front end and evaluators (learn/ltl). Arbitrary
// bytes go to ltl::Parse. Bad input may only ever throw the documented exceptions
// (ParseError from Parse, ParseError/CompileError from Compile, base::InputError from
// evaluation); any other exception, a crash or a sanitizer report is a bug. On a parse the
// target also checks:
//   - round trip: Parse(ToString(tree)) == tree, and ToString of that is the same text;
//   - NnfString() parses and compiles against the same signature;
//   - on the fixed trace, when every term value is provably finite: the exact loss is 0
//     exactly when the Boolean verdict says "satisfied", the NNF text gives the same verdict,
//     and SoftLoss<double> (forward.h) agrees with Evaluator::Loss.
// A failed check prints what differs and stops with __builtin_trap(), which libFuzzer
// reports as a crash and saves the input.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "base/input_error.h"
#include "learn/ltl/ast.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "learn/ltl/forward.h"
#include "learn/ltl/parser.h"

namespace ltldmp::learn::ltl {
namespace {

// `text` as a C string literal body (quotes, backslashes and non-printable bytes escaped).
std::string Escape(std::string_view text) {
  std::string out;
  for (unsigned char ch : text) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch >= 0x20 && ch < 0x7f) {
      out += static_cast<char>(ch);
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", ch);
      out += buffer;
    }
  }
  return out;
}

[[noreturn]] void Fail(const char* check, std::string_view input, const std::string& detail) {
  std::fprintf(stderr, "ltl_parser_fuzz: check failed: %s\n  input: \"%s\"\n  %s\n", check,
               Escape(input).c_str(), detail.c_str());
  __builtin_trap();
}

// Signals p (2-D), q (1-D); constants o (2-D), c (1-D).
const Signature& FuzzSignature() {
  static const Signature signature = [] {
    Signature s;
    s.AddSignal("p", 2);
    s.AddSignal("q", 1);
    s.AddConstant("o", 2);
    s.AddConstant("c", 1);
    return s;
  }();
  return signature;
}

// T = 5 samples, every value in [0, 1], with an exact tie (q[1] == c) and a repeated sample
// so that equalities and d(x) == 0 are reachable.
const Trace& FuzzTrace() {
  static const Trace trace = [] {
    Trace t = MakeZeroTrace(FuzzSignature(), 5);
    t.signals[0] << 0.0, 0.0,  //
        0.25, 0.5,             //
        0.5, 0.5,              //
        0.5, 0.5,              //
        1.0, 1.0;
    t.signals[1] << 0.1, 0.5, 0.9, 0.3, 0.7;
    t.constants[0] << 0.5, 0.5;
    t.constants[1] << 0.5;
    return t;
  }();
  return trace;
}

// An upper bound on |value| of a term over the fuzz trace (every signal and constant value is
// in [0, 1]); infinity when a finite result cannot be promised (division, sqrt of a possibly
// negative value, fractional or negative powers, overflow). Vector literals may be long, so
// norms and dots use the longest literal length as the dimension bound.
double MagnitudeBound(const Term& term, double dim) {
  constexpr double kInf = INFINITY;
  auto arg = [&](int k) { return MagnitudeBound(*term.args[k], dim); };
  switch (term.kind) {
    case TermKind::kNumber:
    case TermKind::kVector: {
      double m = 0;
      for (double v : term.numbers) m = std::fmax(m, std::fabs(v));
      return m;
    }
    case TermKind::kName:
      return 1.0;
    case TermKind::kIndex:
    case TermKind::kSlice:
    case TermKind::kNeg:
    case TermKind::kAbs:
      return arg(0);
    case TermKind::kAdd:
    case TermKind::kSub:
      return arg(0) + arg(1);
    case TermKind::kMul:
      return arg(0) * arg(1);
    case TermKind::kDiv:
    case TermKind::kSqrt:
      return kInf;
    case TermKind::kPow: {
      const double e = term.numbers.empty() ? -1 : term.numbers[0];
      if (!(e >= 0 && e <= 64 && e == std::floor(e))) return kInf;
      return std::pow(std::fmax(arg(0), 1.0), e);
    }
    case TermKind::kNorm:
      return arg(0) * std::sqrt(dim);
    case TermKind::kDot:
      return arg(0) * arg(1) * dim;
    case TermKind::kDist:
      return (arg(0) + arg(1)) * std::sqrt(dim);
    case TermKind::kDiff:
      return 2 * arg(0);
  }
  return kInf;
}

void LongestLiteral(const Term& term, double* dim) {
  if (term.kind == TermKind::kVector)
    *dim = std::fmax(*dim, static_cast<double>(term.numbers.size()));
  for (const TermPtr& a : term.args) LongestLiteral(*a, dim);
}

void LongestLiteral(const Formula& formula, double* dim) {
  if (formula.lhs) LongestLiteral(*formula.lhs, dim);
  if (formula.rhs) LongestLiteral(*formula.rhs, dim);
  for (const FormulaPtr& a : formula.args) LongestLiteral(*a, dim);
}

// True when every term of the formula stays below 1e100 in magnitude on the fuzz trace, so
// that no NaN or infinity can occur (squares of 1e100 do not overflow in norms either).
bool TermsProvablyFinite(const Formula& formula, double dim) {
  for (const TermPtr& t : {formula.lhs, formula.rhs}) {
    if (t && !(MagnitudeBound(*t, dim) < 1e100)) return false;
  }
  for (const FormulaPtr& a : formula.args) {
    if (!TermsProvablyFinite(*a, dim)) return false;
  }
  return true;
}

bool Close(double a, double b) {
  return std::fabs(a - b) <= 1e-8 * (1 + std::fabs(a) + std::fabs(b));
}

void CheckRoundTrip(std::string_view input, const Formula& tree) {
  const std::string text = ToString(tree);
  FormulaPtr again;
  try {
    again = Parse(text);
  } catch (const ParseError& e) {
    Fail("Parse(ToString(tree)) throws", input, "printed: " + text + "\n  error: " + e.what());
  }
  if (*again != tree) {
    Fail("Parse(ToString(tree)) == tree", input,
         "printed: " + text + "\n  reprinted: " + ToString(*again));
  }
  const std::string text2 = ToString(*again);
  if (text2 != text)
    Fail("ToString is stable", input, "printed: " + text + "\n  reprinted: " + text2);
}

void CheckEvaluation(std::string_view input, const FormulaPtr& tree,
                     const std::shared_ptr<const CompiledFormula>& compiled) {
  // NnfString() is documented to parse; it must also compile against the same names.
  const std::string nnf_text = compiled->NnfString();
  std::shared_ptr<const CompiledFormula> nnf;
  try {
    nnf = CompiledFormula::Compile(nnf_text, FuzzSignature());
  } catch (const base::InputError& e) {
    Fail("NnfString() compiles", input, "nnf: " + nnf_text + "\n  error: " + e.what());
  }

  double dim = 2;
  LongestLiteral(*tree, &dim);
  const bool finite = TermsProvablyFinite(*tree, dim);

  const Trace& trace = FuzzTrace();
  const LossOptions options;
  Evaluator evaluator(compiled);
  Evaluator nnf_evaluator(nnf);
  Trace gradient;
  for (int at : {0, 3}) {
    try {
      const double loss = evaluator.Loss(trace, options, at);
      const bool satisfied = evaluator.Satisfied(trace, at);
      const Evaluation e = evaluator.Evaluate(trace, options, at);
      const double grad_loss = evaluator.LossAndGradient(trace, options, at, &gradient);
      if (!finite) continue;
      const std::string where =
          "at " + std::to_string(at) + ", tree " + ToString(*tree) + ", nnf " + nnf_text;
      if (e.satisfied != satisfied) Fail("Evaluate().satisfied == Satisfied()", input, where);
      if ((e.exact_loss == 0) != satisfied) {
        Fail("exact loss == 0 iff satisfied", input,
             where + ": exact_loss " + std::to_string(e.exact_loss) + ", satisfied " +
                 (satisfied ? "true" : "false"));
      }
      const bool nnf_satisfied = nnf_evaluator.Satisfied(trace, at);
      if (nnf_satisfied != satisfied) Fail("NNF has the same verdict", input, where);
      if (!Close(loss, e.loss) || !Close(loss, grad_loss)) {
        Fail("Loss == Evaluate().loss == LossAndGradient()", input,
             where + ": " + std::to_string(loss) + " " + std::to_string(e.loss) + " " +
                 std::to_string(grad_loss));
      }
      const double forward = SoftLoss<double>(*compiled, trace, options, at);
      if (!Close(loss, forward)) {
        Fail("SoftLoss<double> == Evaluator::Loss", input,
             where + ": " + std::to_string(forward) + " vs " + std::to_string(loss));
      }
    } catch (const base::InputError&) {
      // Documented for bad traces/options/at; none of ours is bad, but tolerate it.
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ltl = ltldmp::learn::ltl;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  ltl::FormulaPtr tree;
  try {
    tree = ltl::Parse(input);
  } catch (const ltl::ParseError&) {
    return 0;  // bad input, reported as documented
  }
  ltl::CheckRoundTrip(input, *tree);

  std::shared_ptr<const ltl::CompiledFormula> compiled;
  try {
    compiled = ltl::CompiledFormula::Compile(tree, ltl::FuzzSignature(), input);
  } catch (const ltl::ParseError&) {
    return 0;
  } catch (const ltl::CompileError&) {
    return 0;
  }
  ltl::CheckEvaluation(input, tree, compiled);
  return 0;
}
