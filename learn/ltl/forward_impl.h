#pragma once
// Template implementation of the forward pass: term values over the whole trace, then the
// loss of every node of the negation normal form over the sample range its parent needs.
// soft_loss_impl.h builds SoftLoss on it.
//
// Cost: linear in T per node, except U/R, which cost O(T) per index they are needed at
// (so O(T^2) when nested under another temporal operator), and bounded G/F needed at many
// indices, which cost O(window) per index.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "learn/ltl/forward.h"
#include "learn/ltl/program.h"
#include "learn/ltl/soft_extremum.h"

namespace ltldmp::learn::ltl::internal {

template <typename S>
using Values = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;  // T x dim, one row a sample

// A sample range [lo, hi]; empty when lo > hi.
struct Range {
  int lo = 0;
  int hi = -1;
  bool empty() const { return lo > hi; }
  int size() const { return empty() ? 0 : hi - lo + 1; }
};

// Last sample of the window [t + lo, t + hi] clipped to the trace.
inline int WindowEnd(int t, const Window& window, int length) {
  if (window.hi == Window::kUnbounded) return length - 1;
  return static_cast<int>(std::min<long long>(static_cast<long long>(t) + window.hi, length - 1));
}

// The sample range each node of `list` is needed over, when the root is needed at `at`.
void ComputeRanges(const NodeList& list, int length, int at, std::vector<Range>* ranges);

// Values computed by the forward pass, kept for the Boolean verdict and the adjoint pass.
template <typename S>
struct ForwardState {
  int length = 0;
  std::vector<Values<S>> terms;        // per term node
  std::vector<Range> ranges;           // per nnf node
  std::vector<std::vector<S>> values;  // per nnf node: loss at sample t (valid over range)
  // Unbounded G/F needed at several indices: the raw suffix soft extremum of the child.
  std::vector<std::vector<S>> suffix;
  std::vector<S> scratch;
};

// Euclidean norm that does not underflow to 0 for tiny nonzero vectors and has a zero
// (sub)gradient at 0.
template <typename S, typename Component>
S SafeNorm(int dim, Component component) {
  using std::sqrt;
  S sum(0.0);
  for (int c = 0; c < dim; ++c) sum += component(c) * component(c);
  if (sum == S(0.0)) {
    bool all_zero = true;
    for (int c = 0; c < dim; ++c) all_zero = all_zero && component(c) == S(0.0);
    if (all_zero) return S(0.0);
  }
  if (sum < S(1e-280)) {
    using std::abs;
    S scale(0.0);
    for (int c = 0; c < dim; ++c) scale = std::max(scale, S(abs(component(c))));
    S scaled(0.0);
    for (int c = 0; c < dim; ++c) scaled += (component(c) / scale) * (component(c) / scale);
    return scale * sqrt(scaled);
  }
  return sqrt(sum);
}

// Component c of a T x dim value at sample t, broadcasting a scalar.
template <typename S>
inline const S& At(const Values<S>& v, int t, int c) {
  return v(t, v.cols() == 1 ? 0 : c);
}

template <typename S, typename Op>
void Broadcast(const Values<S>& a, const Values<S>& b, Values<S>* out, Op op) {
  const int rows = static_cast<int>(a.rows());
  const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
  out->resize(rows, dim);
  for (int c = 0; c < dim; ++c) {
    for (int t = 0; t < rows; ++t) (*out)(t, c) = op(At(a, t, c), At(b, t, c));
  }
}

// The value of every term node over the trace, in program order (arguments first). Long only
// because it is one switch with a short case per term kind; splitting it would scatter them.
template <typename S>
void EvaluateTerms(const Program& program, const TraceT<S>& trace, int length,
                   std::vector<Values<S>>* values) {
  using std::abs;
  using std::pow;
  using std::sqrt;
  values->resize(program.terms.size());
  for (size_t k = 0; k < program.terms.size(); ++k) {
    const TermNode& node = program.terms[k];
    Values<S>& out = (*values)[k];
    auto arg = [&](int i) -> const Values<S>& { return (*values)[node.args[i]]; };
    switch (node.kind) {
      case TermKind::kNumber:
        out.setConstant(length, 1, S(node.numbers[0]));
        break;
      case TermKind::kVector:
        out.resize(length, node.dim);
        for (int c = 0; c < node.dim; ++c) out.col(c).setConstant(S(node.numbers[c]));
        break;
      case TermKind::kName:
        if (node.is_signal) {
          out = trace.signals[node.slot];
        } else {
          out.resize(length, node.dim);
          for (int c = 0; c < node.dim; ++c) out.col(c).setConstant(trace.constants[node.slot](c));
        }
        break;
      case TermKind::kIndex:
      case TermKind::kSlice:
        out = arg(0).middleCols(node.first, node.dim);
        break;
      case TermKind::kAdd:
        Broadcast<S>(arg(0), arg(1), &out, [](const S& a, const S& b) { return S(a + b); });
        break;
      case TermKind::kSub:
        Broadcast<S>(arg(0), arg(1), &out, [](const S& a, const S& b) { return S(a - b); });
        break;
      case TermKind::kMul:
        Broadcast<S>(arg(0), arg(1), &out, [](const S& a, const S& b) { return S(a * b); });
        break;
      case TermKind::kDiv:
        Broadcast<S>(arg(0), arg(1), &out, [](const S& a, const S& b) { return S(a / b); });
        break;
      case TermKind::kNeg:
        out = -arg(0);
        break;
      case TermKind::kPow: {
        const double e = node.numbers[0];
        const Values<S>& a = arg(0);
        out.resize(a.rows(), a.cols());
        for (int c = 0; c < a.cols(); ++c) {
          for (int t = 0; t < a.rows(); ++t) {
            out(t, c) = e == 2.0 ? S(a(t, c) * a(t, c)) : S(pow(a(t, c), e));
          }
        }
        break;
      }
      case TermKind::kNorm: {
        const Values<S>& a = arg(0);
        out.resize(length, 1);
        for (int t = 0; t < length; ++t) {
          out(t, 0) = SafeNorm<S>(static_cast<int>(a.cols()), [&](int c) { return a(t, c); });
        }
        break;
      }
      case TermKind::kAbs:
        out = arg(0).unaryExpr([](const S& a) { return S(abs(a)); });
        break;
      case TermKind::kSqrt:
        out = arg(0).unaryExpr([](const S& a) { return S(sqrt(a)); });
        break;
      case TermKind::kDot: {
        const Values<S>& a = arg(0);
        const Values<S>& b = arg(1);
        out.resize(length, 1);
        for (int t = 0; t < length; ++t) {
          S sum(0.0);
          for (int c = 0; c < a.cols(); ++c) sum += a(t, c) * b(t, c);
          out(t, 0) = sum;
        }
        break;
      }
      case TermKind::kDist: {
        const Values<S>& a = arg(0);
        const Values<S>& b = arg(1);
        const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
        out.resize(length, 1);
        for (int t = 0; t < length; ++t) {
          out(t, 0) = SafeNorm<S>(dim, [&](int c) { return S(At(a, t, c) - At(b, t, c)); });
        }
        break;
      }
      case TermKind::kDiff: {
        const Values<S>& a = arg(0);
        out.resize(a.rows(), a.cols());
        out.row(0).setZero();
        for (int t = 1; t < a.rows(); ++t) out.row(t) = a.row(t) - a.row(t - 1);
        break;
      }
    }
  }
}

template <typename S>
inline S Positive(const S& x) {
  return x > S(0.0) ? x : S(0.0);
}

// Loss of a comparison node at sample t (docs/ltl.md, "The loss").
template <typename S>
S AtomLoss(NodeKind kind, const Values<S>& a, const Values<S>& b, int t,
           const LossOptions& options, double margin) {
  using std::abs;
  const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
  S loss(0.0);
  switch (kind) {
    case NodeKind::kLessEqual:
      for (int c = 0; c < dim; ++c) loss += Positive<S>(At(a, t, c) - At(b, t, c) + margin);
      return loss;
    case NodeKind::kGreaterEqual:
      for (int c = 0; c < dim; ++c) loss += Positive<S>(At(b, t, c) - At(a, t, c) + margin);
      return loss;
    case NodeKind::kLess:
    case NodeKind::kGreater: {
      const bool less = kind == NodeKind::kLess;
      for (int c = 0; c < dim; ++c) {
        const S& x = At(a, t, c);
        const S& y = At(b, t, c);
        loss += less ? Positive<S>(x - y + margin) : Positive<S>(y - x + margin);
        if (x == y) loss += S(options.zeta);
      }
      return loss;
    }
    case NodeKind::kEqual:
      if (dim == 1) return S(abs(a(t, 0) - b(t, 0)));
      return SafeNorm<S>(dim, [&](int c) { return S(At(a, t, c) - At(b, t, c)); });
    case NodeKind::kNotEqual: {
      for (int c = 0; c < dim; ++c) {
        if (!(At(a, t, c) == At(b, t, c))) return S(0.0);
      }
      return S(options.zeta);
    }
    default:
      return S(0.0);
  }
}

// Forward pass over the negation normal form; returns the loss at `at`. `gamma` and `margin`
// override the options' (the exact loss is the same pass with both 0). Kept whole on purpose:
// split into one function per kind of node (as adjoint.cc's NodeBackward), the same operations
// compile to different code for ceres::Jet (inlining, and FMA contraction under
// -march=x86-64-v3) and refined weights change in their last bits.
template <typename S>
S ForwardLoss(const Program& program, const TraceT<S>& trace, const LossOptions& options,
              double gamma, double margin, int at, ForwardState<S>* state) {
  const int length = trace.length();
  state->length = length;
  EvaluateTerms(program, trace, length, &state->terms);
  const NodeList& list = program.nnf;
  const int count = static_cast<int>(list.nodes.size());
  ComputeRanges(list, length, at, &state->ranges);
  state->values.resize(count);
  state->suffix.resize(count);
  const SoftNormalization normalization = options.normalization;
  size_t scratch_size = static_cast<size_t>(length);
  for (const FormulaNode& node : list.nodes) scratch_size = std::max(scratch_size, node.children.size());
  std::vector<S>& scratch = state->scratch;
  if (scratch.size() < scratch_size) scratch.resize(scratch_size);

  for (int id = 0; id < count; ++id) {
    const FormulaNode& node = list.nodes[id];
    const Range range = state->ranges[id];
    std::vector<S>& out = state->values[id];
    out.resize(length);
    if (range.empty()) continue;
    auto child = [&](int i) -> const std::vector<S>& { return state->values[node.children[i]]; };
    switch (node.kind) {
      case NodeKind::kTrue:
        for (int t = range.lo; t <= range.hi; ++t) out[t] = S(0.0);
        break;
      case NodeKind::kFalse:
        for (int t = range.lo; t <= range.hi; ++t) out[t] = S(options.false_loss);
        break;
      case NodeKind::kLess:
      case NodeKind::kLessEqual:
      case NodeKind::kEqual:
      case NodeKind::kNotEqual:
      case NodeKind::kGreaterEqual:
      case NodeKind::kGreater: {
        const Values<S>& a = state->terms[node.lhs];
        const Values<S>& b = state->terms[node.rhs];
        for (int t = range.lo; t <= range.hi; ++t) out[t] = AtomLoss(node.kind, a, b, t, options, margin);
        break;
      }
      case NodeKind::kAnd:
      case NodeKind::kOr: {
        const int sign = node.kind == NodeKind::kAnd ? 1 : -1;
        const double empty = sign > 0 ? 0.0 : options.false_loss;
        const int n = static_cast<int>(node.children.size());
        for (int t = range.lo; t <= range.hi; ++t) {
          for (int i = 0; i < n; ++i) scratch[i] = child(i)[t];
          out[t] = SoftExtremum(scratch.data(), n, gamma, normalization, sign, empty);
        }
        break;
      }
      case NodeKind::kNext:
      case NodeKind::kWeakNext: {
        const S at_end(node.kind == NodeKind::kNext ? options.false_loss : 0.0);
        for (int t = range.lo; t <= range.hi; ++t) out[t] = t + 1 < length ? child(0)[t + 1] : at_end;
        break;
      }
      case NodeKind::kAlways:
      case NodeKind::kEventually: {
        const int sign = node.kind == NodeKind::kAlways ? 1 : -1;
        const double empty = sign > 0 ? 0.0 : options.false_loss;
        const std::vector<S>& x = child(0);
        if (!node.window.bounded() && range.size() > 1) {
          // Needed at several indices: one suffix recurrence serves them all.
          std::vector<S>& suffix = state->suffix[id];
          suffix.resize(length);
          suffix[length - 1] = x[length - 1];
          for (int t = length - 2; t >= range.lo; --t) {
            suffix[t] = SoftPair(x[t], suffix[t + 1], gamma, sign);
          }
          for (int t = range.lo; t <= range.hi; ++t) {
            out[t] = suffix[t] + MeanShift(gamma, length - t, normalization, sign);
          }
        } else {
          for (int t = range.lo; t <= range.hi; ++t) {
            const long long from = static_cast<long long>(t) + node.window.lo;
            const int to = WindowEnd(t, node.window, length);
            const int n = from > to ? 0 : to - static_cast<int>(from) + 1;
            out[t] = SoftExtremum(n > 0 ? &x[from] : nullptr, n, gamma, normalization, sign, empty);
          }
        }
        break;
      }
      case NodeKind::kUntil:
      case NodeKind::kRelease: {
        // U: soft min over k of soft max({g_k} + {f_j : t <= j < k}); R: the mirror image.
        const int outer = node.kind == NodeKind::kUntil ? -1 : 1;
        const int inner = -outer;
        const double empty = outer < 0 ? options.false_loss : 0.0;
        const std::vector<S>& f = child(0);
        const std::vector<S>& g = child(1);
        for (int t = range.lo; t <= range.hi; ++t) {
          const long long from = static_cast<long long>(t) + node.window.lo;
          const int to = WindowEnd(t, node.window, length);
          if (from > to) {
            out[t] = S(empty);
            continue;
          }
          S prefix(0.0);  // soft extremum of f over [t, k)
          for (int k = t; k <= to; ++k) {
            if (k >= from) {
              const S value = k == t ? g[k] : SoftPair(g[k], prefix, gamma, inner);
              scratch[k - from] = value + MeanShift(gamma, k - t + 1, normalization, inner);
            }
            if (k < to) prefix = k == t ? f[k] : SoftPair(prefix, f[k], gamma, inner);
          }
          out[t] = SoftExtremum(scratch.data(), to - static_cast<int>(from) + 1, gamma,
                                normalization, outer, empty);
        }
        break;
      }
      default:
        // Not, Implies and WeakUntil never occur in the negation normal form.
        break;
    }
  }
  return state->values[list.root][at];
}

}  // namespace ltldmp::learn::ltl::internal
