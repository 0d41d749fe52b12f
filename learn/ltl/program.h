#pragma once
// The compiled, flat form of a formula that the evaluators run (internal to learn/ltl):
// terms and formula nodes in arrays, children before parents, names resolved to slots and
// every term's dimension known. One term array serves the formula programs: `semantic`, the
// formula as written (for the Boolean verdict), and `nnf`, its negation normal form (for the
// losses), in which only kTrue/kFalse, comparisons, kAnd/kOr and the temporal operators
// kNext, kWeakNext, kAlways, kEventually, kUntil, kRelease occur; `robustness`, a negation
// normal form for the signed robustness semantics, is built only where it differs from nnf.

#include <string>
#include <vector>

#include "learn/ltl/ast.h"

namespace ltldmp::learn::ltl::internal {

struct TermNode {
  TermKind kind = TermKind::kNumber;
  int dim = 1;               // number of components of the value at each sample
  bool is_signal = false;    // kName: a signal (T x dim) or a constant (dim)
  int slot = -1;             // kName: index into the trace's signals or constants
  std::string name;          // kName, for printing
  std::vector<double> numbers;  // kNumber/kVector literal, kPow exponent
  int first = 0, last = 0;   // kIndex, kSlice
  std::vector<int> args;     // indices into Program::terms
  bool time_varying = false; // depends on a signal
  int column = 0;
};

enum class NodeKind {
  kTrue,
  kFalse,
  kLess,
  kLessEqual,
  kEqual,
  kNotEqual,
  kGreaterEqual,
  kGreater,
  kNot,
  kAnd,
  kOr,
  kImplies,
  kNext,
  kWeakNext,
  kAlways,
  kEventually,
  kUntil,
  kWeakUntil,
  kRelease,
};

struct FormulaNode {
  NodeKind kind = NodeKind::kTrue;
  int lhs = -1, rhs = -1;     // comparisons: indices into Program::terms
  std::vector<int> children;  // indices into the same node array
  Window window;
};

struct NodeList {
  std::vector<FormulaNode> nodes;  // children before parents
  int root = -1;
};

struct Program {
  std::vector<TermNode> terms;  // args before users
  NodeList semantic;            // as written
  NodeList nnf;                 // negation normal form
  // The negation normal form the signed robustness semantics run: nnf, except that a negated
  // f W g is (!f R !g) & F !f, the dual of its expansion (f U g) | G f, where nnf has the
  // Boolean equivalent (f & !g) U (!f & !g) (kept for the loss, docs/ltl.md). Only the dual
  // keeps rho(!f) = -rho(f). Empty when the two would be equal (no negated W): use
  // RobustnessNodes().
  NodeList robustness;
};

inline const NodeList& RobustnessNodes(const Program& program) {
  return program.robustness.nodes.empty() ? program.nnf : program.robustness;
}

bool IsComparison(NodeKind kind);

// Formula text of term `id`, for messages.
std::string TermToString(const Program& program, int id);

}  // namespace ltldmp::learn::ltl::internal
