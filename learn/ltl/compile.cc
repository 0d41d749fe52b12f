#include "learn/ltl/compile.h"

#include <cmath>
#include <map>
#include <utility>

#include "base/check.h"
#include "base/input_error.h"
#include "learn/ltl/parser.h"

namespace ltldmp::learn::ltl {

using internal::FormulaNode;
using internal::NodeKind;
using internal::NodeList;
using internal::Program;
using internal::TermNode;

namespace internal {
bool IsComparison(NodeKind kind) {
  return kind == NodeKind::kLess || kind == NodeKind::kLessEqual || kind == NodeKind::kEqual ||
         kind == NodeKind::kNotEqual || kind == NodeKind::kGreaterEqual ||
         kind == NodeKind::kGreater;
}
}  // namespace internal

// ------------------------------------------------------------------------------------------------
// Signature
// ------------------------------------------------------------------------------------------------

void Signature::CheckNew(const std::string& name, int dim) const {
  if (name.empty()) throw base::InputError("signature: a name must not be empty");
  if (dim < 1) {
    throw base::InputError("signature: '" + name + "' must have dimension >= 1, got " +
                           std::to_string(dim));
  }
  if (FindSignal(name) || FindConstant(name)) {
    throw base::InputError("signature: the name '" + name + "' is already taken");
  }
}

int Signature::AddSignal(std::string name, int dim) {
  CheckNew(name, dim);
  signals_.push_back({std::move(name), dim});
  return static_cast<int>(signals_.size()) - 1;
}

int Signature::AddConstant(std::string name, int dim) {
  CheckNew(name, dim);
  constants_.push_back({std::move(name), dim});
  return static_cast<int>(constants_.size()) - 1;
}

namespace {
std::optional<int> FindEntry(const std::vector<Signature::Entry>& entries,
                             std::string_view name) {
  for (size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}
}  // namespace

std::optional<int> Signature::FindSignal(std::string_view name) const {
  return FindEntry(signals_, name);
}
std::optional<int> Signature::FindConstant(std::string_view name) const {
  return FindEntry(constants_, name);
}

CompileError::CompileError(std::string_view text, int column, const std::string& message)
    : base::InputError(FormatSourceError(text, column, message)),
      column_(column),
      reason_(message) {}

Trace MakeZeroTrace(const Signature& signature, int length) {
  Trace trace;
  for (const auto& entry : signature.signals()) {
    trace.signals.push_back(Eigen::MatrixXd::Zero(length, entry.dim));
  }
  for (const auto& entry : signature.constants()) {
    trace.constants.push_back(Eigen::VectorXd::Zero(entry.dim));
  }
  return trace;
}

// ------------------------------------------------------------------------------------------------
// Compilation
// ------------------------------------------------------------------------------------------------

namespace {

std::string DimText(int dim) { return dim == 1 ? "a scalar" : "a " + std::to_string(dim) + "-D vector"; }

class Compiler {
 public:
  Compiler(const Signature& signature, std::string_view text, Program* program)
      : signature_(signature), text_(text), program_(program) {}

  int CompileSemantic(const Formula& formula) {
    FormulaNode node;
    switch (formula.kind) {
      case FormulaKind::kTrue:
        node.kind = NodeKind::kTrue;
        break;
      case FormulaKind::kFalse:
        node.kind = NodeKind::kFalse;
        break;
      case FormulaKind::kCompare: {
        node.kind = ComparisonKind(formula.comparison);
        const auto [lhs, rhs] = CompileAtomTerms(formula);
        node.lhs = lhs;
        node.rhs = rhs;
        break;
      }
      default:
        node.kind = StructuralKind(formula.kind);
        node.window = formula.window;
        for (const FormulaPtr& arg : formula.args) node.children.push_back(CompileSemantic(*arg));
    }
    return Push(&program_->semantic, std::move(node));
  }

  // Negation normal form of `formula` (negated when `negate`), appended to program_->nnf, or
  // with `for_robustness` to program_->robustness (see program.h: only a negated W differs).
  int Lower(const Formula& formula, bool negate) {
    NodeList* list = target();
    auto make = [&](NodeKind kind, std::vector<int> children, Window window = {}) {
      FormulaNode node;
      node.kind = kind;
      node.children = std::move(children);
      node.window = window;
      return Push(list, std::move(node));
    };
    switch (formula.kind) {
      case FormulaKind::kTrue:
      case FormulaKind::kFalse: {
        const bool value = (formula.kind == FormulaKind::kTrue) != negate;
        return make(value ? NodeKind::kTrue : NodeKind::kFalse, {});
      }
      case FormulaKind::kCompare:
        return LowerComparison(formula, negate);
      case FormulaKind::kNot:
        return Lower(*formula.args[0], !negate);
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        std::vector<int> children;
        for (const FormulaPtr& arg : formula.args) children.push_back(Lower(*arg, negate));
        const bool conjunction = (formula.kind == FormulaKind::kAnd) != negate;
        return make(conjunction ? NodeKind::kAnd : NodeKind::kOr, std::move(children));
      }
      case FormulaKind::kImplies: {
        // a -> b is !a | b; its negation is a & !b.
        const int a = Lower(*formula.args[0], !negate);
        const int b = Lower(*formula.args[1], negate);
        return make(negate ? NodeKind::kAnd : NodeKind::kOr, {a, b});
      }
      case FormulaKind::kNext:
      case FormulaKind::kWeakNext: {
        // On finite traces !X f = WX !f and !WX f = X !f.
        const bool strong = (formula.kind == FormulaKind::kNext) != negate;
        return make(strong ? NodeKind::kNext : NodeKind::kWeakNext,
                    {Lower(*formula.args[0], negate)});
      }
      case FormulaKind::kAlways:
      case FormulaKind::kEventually: {
        const bool always = (formula.kind == FormulaKind::kAlways) != negate;
        return make(always ? NodeKind::kAlways : NodeKind::kEventually,
                    {Lower(*formula.args[0], negate)}, formula.window);
      }
      case FormulaKind::kUntil:
      case FormulaKind::kRelease: {
        // !(f U g) = !f R !g and !(f R g) = !f U !g, with the same window.
        const bool until = (formula.kind == FormulaKind::kUntil) != negate;
        const int f = Lower(*formula.args[0], negate);
        const int g = Lower(*formula.args[1], negate);
        return make(until ? NodeKind::kUntil : NodeKind::kRelease, {f, g}, formula.window);
      }
      case FormulaKind::kWeakUntil: {
        const Formula& f = *formula.args[0];
        const Formula& g = *formula.args[1];
        if (!negate) {
          // f W g = (f U g) | G f
          const int until = make(NodeKind::kUntil, {Lower(f, false), Lower(g, false)});
          const int always = make(NodeKind::kAlways, {Lower(f, false)});
          return make(NodeKind::kOr, {until, always});
        }
        negated_weak_until_ = true;
        if (for_robustness_) {
          // !(f W g) = !((f U g) | G f) = (!f R !g) & F !f: the dual of the expansion above
          // node for node, so that a signed robustness gives rho(!(f W g)) = -rho(f W g).
          const int release = make(NodeKind::kRelease, {Lower(f, true), Lower(g, true)});
          const int eventually = make(NodeKind::kEventually, {Lower(f, true)});
          return make(NodeKind::kAnd, {release, eventually});
        }
        // !(f W g) = (f & !g) U (!f & !g)
        const int left = make(NodeKind::kAnd, {Lower(f, false), Lower(g, true)});
        const int right = make(NodeKind::kAnd, {Lower(f, true), Lower(g, true)});
        return make(NodeKind::kUntil, {left, right});
      }
    }
    LTLDMP_DEMAND(!"unknown formula kind");
  }

 private:
  [[noreturn]] void Fail(int column, const std::string& message) const {
    throw CompileError(text_, column, message);
  }

  static int Push(NodeList* list, FormulaNode node) {
    list->nodes.push_back(std::move(node));
    list->root = static_cast<int>(list->nodes.size()) - 1;
    return list->root;
  }

  static NodeKind ComparisonKind(Comparison comparison) {
    switch (comparison) {
      case Comparison::kLess: return NodeKind::kLess;
      case Comparison::kLessEqual: return NodeKind::kLessEqual;
      case Comparison::kEqual: return NodeKind::kEqual;
      case Comparison::kNotEqual: return NodeKind::kNotEqual;
      case Comparison::kGreaterEqual: return NodeKind::kGreaterEqual;
      case Comparison::kGreater: return NodeKind::kGreater;
    }
    LTLDMP_DEMAND(!"unknown comparison");
  }

  static NodeKind StructuralKind(FormulaKind kind) {
    switch (kind) {
      case FormulaKind::kNot: return NodeKind::kNot;
      case FormulaKind::kAnd: return NodeKind::kAnd;
      case FormulaKind::kOr: return NodeKind::kOr;
      case FormulaKind::kImplies: return NodeKind::kImplies;
      case FormulaKind::kNext: return NodeKind::kNext;
      case FormulaKind::kWeakNext: return NodeKind::kWeakNext;
      case FormulaKind::kAlways: return NodeKind::kAlways;
      case FormulaKind::kEventually: return NodeKind::kEventually;
      case FormulaKind::kUntil: return NodeKind::kUntil;
      case FormulaKind::kWeakUntil: return NodeKind::kWeakUntil;
      case FormulaKind::kRelease: return NodeKind::kRelease;
      default: LTLDMP_DEMAND(!"not a structural kind");
    }
  }

  // The terms of a comparison are compiled once and shared by both programs.
  std::pair<int, int> CompileAtomTerms(const Formula& formula) {
    auto found = atom_terms_.find(&formula);
    if (found != atom_terms_.end()) return found->second;
    const int lhs = CompileTerm(*formula.lhs);
    const int rhs = CompileTerm(*formula.rhs);
    const int dl = program_->terms[lhs].dim, dr = program_->terms[rhs].dim;
    if (dl != dr && dl != 1 && dr != 1) {
      Fail(formula.column, "dimension mismatch: cannot compare " + DimText(dl) + " with " +
                               DimText(dr) + " (expected equal dimensions or a scalar)");
    }
    atom_terms_[&formula] = {lhs, rhs};
    return {lhs, rhs};
  }

  int LowerComparison(const Formula& formula, bool negate) {
    const auto [lhs, rhs] = CompileAtomTerms(formula);
    NodeKind kind = ComparisonKind(formula.comparison);
    const int dim = std::max(program_->terms[lhs].dim, program_->terms[rhs].dim);
    auto atom = [&](NodeKind atom_kind, int a, int b) {
      FormulaNode node;
      node.kind = atom_kind;
      node.lhs = a;
      node.rhs = b;
      return Push(target(), std::move(node));
    };
    if (!negate) return atom(kind, lhs, rhs);
    NodeKind negated;
    switch (kind) {
      case NodeKind::kEqual: return atom(NodeKind::kNotEqual, lhs, rhs);
      case NodeKind::kNotEqual: return atom(NodeKind::kEqual, lhs, rhs);
      case NodeKind::kLess: negated = NodeKind::kGreaterEqual; break;
      case NodeKind::kLessEqual: negated = NodeKind::kGreater; break;
      case NodeKind::kGreaterEqual: negated = NodeKind::kLess; break;
      case NodeKind::kGreater: negated = NodeKind::kLessEqual; break;
      default: LTLDMP_DEMAND(!"not a comparison");
    }
    if (dim == 1) return atom(negated, lhs, rhs);
    // A vector order holds when every component holds, so its negation holds when some
    // component's negation does: one disjunct per component.
    std::vector<int> disjuncts;
    for (int k = 0; k < dim; ++k) {
      disjuncts.push_back(atom(negated, Component(lhs, k), Component(rhs, k)));
    }
    FormulaNode any;
    any.kind = NodeKind::kOr;
    any.children = std::move(disjuncts);
    return Push(target(), std::move(any));
  }

  // Component k of term `id`, or the term itself when it is a scalar (broadcast).
  int Component(int id, int k) {
    if (program_->terms[id].dim == 1) return id;
    TermNode node;
    node.kind = TermKind::kIndex;
    node.dim = 1;
    node.first = k;
    node.last = k + 1;
    node.args = {id};
    node.time_varying = program_->terms[id].time_varying;
    node.column = program_->terms[id].column;
    return PushTerm(std::move(node));
  }

  int PushTerm(TermNode node) {
    program_->terms.push_back(std::move(node));
    return static_cast<int>(program_->terms.size()) - 1;
  }

  int CompileTerm(const Term& term) {
    TermNode node;
    node.kind = term.kind;
    node.column = term.column;
    node.numbers = term.numbers;
    node.first = term.first;
    node.last = term.last;
    for (const TermPtr& arg : term.args) node.args.push_back(CompileTerm(*arg));
    auto arg_dim = [&](int i) { return program_->terms[node.args[i]].dim; };
    for (int arg : node.args) node.time_varying |= program_->terms[arg].time_varying;
    switch (term.kind) {
      case TermKind::kNumber:
        node.dim = 1;
        break;
      case TermKind::kVector:
        node.dim = static_cast<int>(term.numbers.size());
        break;
      case TermKind::kName:
        Resolve(term, &node);
        break;
      case TermKind::kIndex:
      case TermKind::kSlice:
        if (term.last > arg_dim(0)) {
          const std::string what = term.kind == TermKind::kIndex
                                       ? "index " + std::to_string(term.first)
                                       : "slice [" + std::to_string(term.first) + ":" +
                                             std::to_string(term.last) + "]";
          Fail(term.column, what + " is out of range for " + DimText(arg_dim(0)) +
                                " (valid components are 0.." + std::to_string(arg_dim(0) - 1) +
                                ")");
        }
        node.dim = term.last - term.first;
        break;
      case TermKind::kAdd:
      case TermKind::kSub:
      case TermKind::kMul:
      case TermKind::kDiv: {
        const int a = arg_dim(0), b = arg_dim(1);
        if (a != b && a != 1 && b != 1) {
          static const char* const kSymbols[] = {"+", "-", "*", "/"};
          Fail(term.column,
               std::string("dimension mismatch in '") +
                   kSymbols[static_cast<int>(term.kind) - static_cast<int>(TermKind::kAdd)] +
                   "': " + DimText(a) + " and " + DimText(b) +
                   " (expected equal dimensions or a scalar)");
        }
        node.dim = std::max(a, b);
        break;
      }
      case TermKind::kNeg:
      case TermKind::kAbs:
      case TermKind::kSqrt:
      case TermKind::kDiff:
        node.dim = arg_dim(0);
        break;
      case TermKind::kPow:
        if (!std::isfinite(term.numbers[0])) Fail(term.column, "the exponent must be finite");
        node.dim = arg_dim(0);
        break;
      case TermKind::kNorm:
        node.dim = 1;
        break;
      case TermKind::kDot:
      case TermKind::kDist: {
        const int a = arg_dim(0), b = arg_dim(1);
        const bool ok = term.kind == TermKind::kDot ? a == b : (a == b || a == 1 || b == 1);
        if (!ok) {
          Fail(term.column, std::string(term.kind == TermKind::kDot ? "dot" : "dist") +
                                ": dimension mismatch between " + DimText(a) + " and " +
                                DimText(b) + " (expected equal dimensions)");
        }
        node.dim = 1;
        break;
      }
    }
    return PushTerm(std::move(node));
  }

  void Resolve(const Term& term, TermNode* node) const {
    node->name = term.name;
    if (auto slot = signature_.FindSignal(term.name)) {
      node->is_signal = true;
      node->slot = *slot;
      node->dim = signature_.signals()[*slot].dim;
      node->time_varying = true;
      return;
    }
    if (auto slot = signature_.FindConstant(term.name)) {
      node->is_signal = false;
      node->slot = *slot;
      node->dim = signature_.constants()[*slot].dim;
      return;
    }
    std::string known;
    for (const auto& entry : signature_.signals()) known += (known.empty() ? "" : ", ") + entry.name;
    std::string constants;
    for (const auto& entry : signature_.constants()) {
      constants += (constants.empty() ? "" : ", ") + entry.name;
    }
    Fail(term.column, "unknown name '" + term.name + "' (signals: " +
                          (known.empty() ? "none" : known) +
                          "; constants: " + (constants.empty() ? "none" : constants) + ")");
  }

  const Signature& signature_;
  std::string_view text_;
  Program* program_;
  std::map<const Formula*, std::pair<int, int>> atom_terms_;
  bool for_robustness_ = false;      // Lower appends to program_->robustness
  bool negated_weak_until_ = false;  // Lower met a negated W

 public:
  // Lower `formula` into program_->robustness too if the negation normal form has a negated W
  // (otherwise the robustness runs program_->nnf).
  void LowerForRobustnessIfNeeded(const Formula& formula) {
    if (!negated_weak_until_) return;
    for_robustness_ = true;
    Lower(formula, /*negate=*/false);
    for_robustness_ = false;
  }

 private:
  NodeList* target() { return for_robustness_ ? &program_->robustness : &program_->nnf; }
};

// Back from the flat program to a parse tree, for printing.
TermPtr ToTerm(const Program& program, int id) {
  const TermNode& node = program.terms[id];
  auto arg = [&](int i) { return ToTerm(program, node.args[i]); };
  switch (node.kind) {
    case TermKind::kNumber: return MakeNumber(node.numbers[0]);
    case TermKind::kVector: return MakeVector(node.numbers);
    case TermKind::kName: return MakeName(node.name);
    case TermKind::kIndex: return MakeIndex(arg(0), node.first);
    case TermKind::kSlice: return MakeSlice(arg(0), node.first, node.last);
    case TermKind::kPow: return MakePow(arg(0), node.numbers[0]);
    default: {
      std::vector<TermPtr> args;
      for (size_t i = 0; i < node.args.size(); ++i) args.push_back(arg(static_cast<int>(i)));
      return MakeTerm(node.kind, std::move(args));
    }
  }
}

FormulaPtr ToFormula(const Program& program, const NodeList& list, int id) {
  const FormulaNode& node = list.nodes[id];
  std::vector<FormulaPtr> args;
  for (int child : node.children) args.push_back(ToFormula(program, list, child));
  auto compare = [&](Comparison comparison) {
    return MakeCompare(ToTerm(program, node.lhs), comparison, ToTerm(program, node.rhs));
  };
  switch (node.kind) {
    case NodeKind::kTrue: return MakeConstant(true);
    case NodeKind::kFalse: return MakeConstant(false);
    case NodeKind::kLess: return compare(Comparison::kLess);
    case NodeKind::kLessEqual: return compare(Comparison::kLessEqual);
    case NodeKind::kEqual: return compare(Comparison::kEqual);
    case NodeKind::kNotEqual: return compare(Comparison::kNotEqual);
    case NodeKind::kGreaterEqual: return compare(Comparison::kGreaterEqual);
    case NodeKind::kGreater: return compare(Comparison::kGreater);
    case NodeKind::kNot: return MakeFormula(FormulaKind::kNot, std::move(args));
    case NodeKind::kAnd: return MakeFormula(FormulaKind::kAnd, std::move(args));
    case NodeKind::kOr: return MakeFormula(FormulaKind::kOr, std::move(args));
    case NodeKind::kImplies: return MakeFormula(FormulaKind::kImplies, std::move(args));
    case NodeKind::kNext: return MakeFormula(FormulaKind::kNext, std::move(args));
    case NodeKind::kWeakNext: return MakeFormula(FormulaKind::kWeakNext, std::move(args));
    case NodeKind::kAlways: return MakeFormula(FormulaKind::kAlways, std::move(args), node.window);
    case NodeKind::kEventually:
      return MakeFormula(FormulaKind::kEventually, std::move(args), node.window);
    case NodeKind::kUntil: return MakeFormula(FormulaKind::kUntil, std::move(args), node.window);
    case NodeKind::kWeakUntil: return MakeFormula(FormulaKind::kWeakUntil, std::move(args));
    case NodeKind::kRelease:
      return MakeFormula(FormulaKind::kRelease, std::move(args), node.window);
  }
  LTLDMP_DEMAND(!"unknown node kind");
}

}  // namespace

namespace internal {
std::string TermToString(const Program& program, int id) { return ToString(*ToTerm(program, id)); }
}  // namespace internal

std::shared_ptr<const CompiledFormula> CompiledFormula::Compile(std::string_view text,
                                                                const Signature& signature) {
  return Compile(Parse(text), signature, text);
}

std::shared_ptr<const CompiledFormula> CompiledFormula::Compile(FormulaPtr formula,
                                                                const Signature& signature,
                                                                std::string_view text) {
  if (!formula) throw base::InputError("CompiledFormula::Compile: null formula");
  std::shared_ptr<CompiledFormula> compiled(new CompiledFormula());
  compiled->signature_ = signature;
  compiled->formula_ = std::move(formula);
  Compiler compiler(compiled->signature_, text, &compiled->program_);
  compiler.CompileSemantic(*compiled->formula_);
  compiler.Lower(*compiled->formula_, /*negate=*/false);
  compiler.LowerForRobustnessIfNeeded(*compiled->formula_);
  return compiled;
}

std::string CompiledFormula::NnfString() const {
  return ToString(*ToFormula(program_, program_.nnf, program_.nnf.root));
}

void CompiledFormula::CheckTrace(const Trace& trace) const {
  const auto& signals = signature_.signals();
  const auto& constants = signature_.constants();
  if (trace.signals.size() != signals.size()) {
    throw base::InputError("trace: expected " + std::to_string(signals.size()) + " signals, got " +
                           std::to_string(trace.signals.size()));
  }
  if (trace.constants.size() != constants.size()) {
    throw base::InputError("trace: expected " + std::to_string(constants.size()) +
                           " constants, got " + std::to_string(trace.constants.size()));
  }
  if (signals.empty()) {
    throw base::InputError("trace: a formula is evaluated over at least one signal");
  }
  const Eigen::Index length = trace.signals[0].rows();
  if (length < 1) throw base::InputError("trace: empty (no samples)");
  for (size_t k = 0; k < signals.size(); ++k) {
    const Eigen::MatrixXd& values = trace.signals[k];
    if (values.rows() != length || values.cols() != signals[k].dim) {
      throw base::InputError("trace: signal '" + signals[k].name + "' expected " +
                             std::to_string(length) + " x " + std::to_string(signals[k].dim) +
                             " values, got " + std::to_string(values.rows()) + " x " +
                             std::to_string(values.cols()));
    }
    if (!values.allFinite()) {
      for (Eigen::Index t = 0; t < values.rows(); ++t) {
        for (Eigen::Index c = 0; c < values.cols(); ++c) {
          if (!std::isfinite(values(t, c))) {
            throw base::InputError("trace: signal '" + signals[k].name + "' sample " +
                                   std::to_string(t) + " component " + std::to_string(c) + " is " +
                                   std::to_string(values(t, c)) + " (expected a finite number)");
          }
        }
      }
    }
  }
  for (size_t k = 0; k < constants.size(); ++k) {
    const Eigen::VectorXd& values = trace.constants[k];
    if (values.size() != constants[k].dim) {
      throw base::InputError("trace: constant '" + constants[k].name + "' expected " +
                             std::to_string(constants[k].dim) + " values, got " +
                             std::to_string(values.size()));
    }
    for (Eigen::Index c = 0; c < values.size(); ++c) {
      if (!std::isfinite(values(c))) {
        throw base::InputError("trace: constant '" + constants[k].name + "' component " +
                               std::to_string(c) + " is " + std::to_string(values(c)) +
                               " (expected a finite number)");
      }
    }
  }
}

}  // namespace ltldmp::learn::ltl
