#pragma once
// Template implementation of the signed robustness forward pass (internal to learn/ltl): the
// term values over the trace (shared with the loss, forward_impl.h), then the robustness of
// every node of the negation normal form over the sample range its parent needs, combined by
// robust_combine.h. Include it to instantiate Robustness for a scalar such as ceres::Jet.
//
// Cost: linear in T per node and sample for Boolean nodes; O(window) per sample for G/F;
// O(window^2) per sample for U/R, whose inner conjunction over the prefix is n-ary (AGM and
// D-GMSR are not associative, so it cannot be folded pairwise).

#include <algorithm>
#include <vector>

#include "learn/ltl/forward_impl.h"
#include "learn/ltl/robust_combine.h"

namespace ltldmp::learn::ltl::internal {

template <typename S>
struct RobustnessState {
  int length = 0;
  std::vector<Values<S>> terms;        // per term node
  std::vector<Range> ranges;           // per nnf node
  std::vector<std::vector<S>> values;  // per nnf node: robustness at sample t (over range)
  std::vector<S> outer, inner;         // scratch: a window's values, an Until prefix
};

// Robustness r of one component of an order, in the trace's units: how far it is from failing.
template <typename S>
S OrderMargin(NodeKind kind, const S& x, const S& y) {
  return kind == NodeKind::kLess || kind == NodeKind::kLessEqual ? S(y - x) : S(x - y);
}

// Robustness of a comparison node at sample t, after the semantics' atom map. A vector order
// is the conjunction of its components; = and != are -|a - b| and |a - b| (Euclidean norm).
// `scratch` holds at least dim values.
template <typename S>
S AtomRobustness(const SemanticsSpec& spec, NodeKind kind, const Values<S>& a, const Values<S>& b,
                 int t, S* scratch) {
  using std::abs;
  const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
  if (kind == NodeKind::kEqual || kind == NodeKind::kNotEqual) {
    const S norm = dim == 1 ? S(abs(a(t, 0) - b(t, 0)))
                            : SafeNorm<S>(dim, [&](int c) { return S(At(a, t, c) - At(b, t, c)); });
    return AtomMap(spec, kind == NodeKind::kEqual ? S(-norm) : norm, nullptr);
  }
  for (int c = 0; c < dim; ++c) {
    scratch[c] = AtomMap(spec, OrderMargin(kind, At(a, t, c), At(b, t, c)), nullptr);
  }
  return Combine(spec, scratch, dim, +1, nullptr);
}

// The Until (sign +1) or Release (sign -1) value at t: U is the temporal disjunction over k of
// the conjunction of {g_k} and {f_j : t <= j < k}; R is the conjunction over k of the
// disjunction of the same sets. Fills `outer` with the inner values, one per k in the window.
template <typename S>
S UntilValue(const SemanticsSpec& spec, int sign, const std::vector<S>& f, const std::vector<S>& g,
             long long from, int to, int t, std::vector<S>* outer, std::vector<S>* inner) {
  const int count = static_cast<int>(to - from + 1);
  for (int k = static_cast<int>(from); k <= to; ++k) {
    S* args = inner->data();
    args[0] = g[k];
    for (int j = t; j < k; ++j) args[1 + j - t] = f[j];
    (*outer)[k - from] = Combine(spec, args, 1 + k - t, sign, nullptr);
  }
  return sign > 0 ? TemporalDisjunction(spec, outer->data(), count, nullptr)
                  : Combine(spec, outer->data(), count, +1, nullptr);
}

// Forward pass over the negation normal form; returns the robustness at `at`.
template <typename S>
S ForwardRobustness(const Program& program, const TraceT<S>& trace, const SemanticsSpec& spec,
                    int at, RobustnessState<S>* state) {
  const int length = trace.length();
  state->length = length;
  EvaluateTerms(program, trace, length, &state->terms);
  const NodeList& list = RobustnessNodes(program);
  const int count = static_cast<int>(list.nodes.size());
  ComputeRanges(list, length, at, &state->ranges);
  state->values.resize(count);
  size_t widest = static_cast<size_t>(length) + 1;
  for (const FormulaNode& node : list.nodes) widest = std::max(widest, node.children.size());
  for (const TermNode& term : program.terms)
    widest = std::max(widest, static_cast<size_t>(term.dim));
  if (state->outer.size() < widest) state->outer.resize(widest);
  if (state->inner.size() < widest) state->inner.resize(widest);
  const S top(TrueValue(spec)), bottom(FalseValue(spec));

  for (int id = 0; id < count; ++id) {
    const FormulaNode& node = list.nodes[id];
    const Range range = state->ranges[id];
    std::vector<S>& out = state->values[id];
    out.resize(length);
    if (range.empty()) continue;
    auto child = [&](int i) -> const std::vector<S>& { return state->values[node.children[i]]; };
    S* scratch = state->outer.data();
    switch (node.kind) {
      case NodeKind::kTrue:
      case NodeKind::kFalse:
        for (int t = range.lo; t <= range.hi; ++t)
          out[t] = node.kind == NodeKind::kTrue ? top : bottom;
        break;
      case NodeKind::kLess:
      case NodeKind::kLessEqual:
      case NodeKind::kEqual:
      case NodeKind::kNotEqual:
      case NodeKind::kGreaterEqual:
      case NodeKind::kGreater: {
        const Values<S>& a = state->terms[node.lhs];
        const Values<S>& b = state->terms[node.rhs];
        for (int t = range.lo; t <= range.hi; ++t) {
          out[t] = AtomRobustness(spec, node.kind, a, b, t, scratch);
        }
        break;
      }
      case NodeKind::kAnd:
      case NodeKind::kOr: {
        const int sign = node.kind == NodeKind::kAnd ? 1 : -1;
        const int n = static_cast<int>(node.children.size());
        for (int t = range.lo; t <= range.hi; ++t) {
          for (int i = 0; i < n; ++i) scratch[i] = child(i)[t];
          out[t] = Combine(spec, scratch, n, sign, nullptr);
        }
        break;
      }
      case NodeKind::kNext:
      case NodeKind::kWeakNext: {
        const S& at_end = node.kind == NodeKind::kNext ? bottom : top;
        for (int t = range.lo; t <= range.hi; ++t)
          out[t] = t + 1 < length ? child(0)[t + 1] : at_end;
        break;
      }
      case NodeKind::kAlways:
      case NodeKind::kEventually: {
        const std::vector<S>& x = child(0);
        for (int t = range.lo; t <= range.hi; ++t) {
          const long long from = static_cast<long long>(t) + node.window.lo;
          const int to = WindowEnd(t, node.window, length);
          const int n = from > to ? 0 : to - static_cast<int>(from) + 1;
          for (int i = 0; i < n; ++i) scratch[i] = x[from + i];
          out[t] = node.kind == NodeKind::kAlways ? Combine(spec, scratch, n, +1, nullptr)
                                                  : TemporalDisjunction(spec, scratch, n, nullptr);
        }
        break;
      }
      case NodeKind::kUntil:
      case NodeKind::kRelease: {
        const int sign = node.kind == NodeKind::kUntil ? 1 : -1;
        for (int t = range.lo; t <= range.hi; ++t) {
          const long long from = static_cast<long long>(t) + node.window.lo;
          const int to = WindowEnd(t, node.window, length);
          if (from > to) {
            out[t] = sign > 0 ? bottom : top;
            continue;
          }
          out[t] =
              UntilValue(spec, sign, child(0), child(1), from, to, t, &state->outer, &state->inner);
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

inline SemanticsSpec SpecOf(const LossOptions& options, Part part) {
  return SemanticsSpec{options.semantics, part, options.robustness};
}

// The robustness that training and the verdict read: the semantics' value, or for cumulative
// robustness rho+ when it is > 0 and rho- otherwise (the sign then agrees with the verdict;
// docs/ltl.md). `positive` and `negative`, when not null, receive cumulative's two parts.
template <typename S>
S RobustnessOf(const Program& program, const TraceT<S>& trace, const LossOptions& options, int at,
               RobustnessState<S>* state, S* positive = nullptr, S* negative = nullptr) {
  if (options.semantics != Semantics::kCumulative) {
    return ForwardRobustness(program, trace, SpecOf(options, Part::kValue), at, state);
  }
  const S plus = ForwardRobustness(program, trace, SpecOf(options, Part::kPositive), at, state);
  const S minus = ForwardRobustness(program, trace, SpecOf(options, Part::kNegative), at, state);
  if (positive != nullptr) *positive = plus;
  if (negative != nullptr) *negative = minus;
  return plus > S(0.0) ? plus : minus;
}

// The training loss of a signed semantics: the hinge max(0, margin - rho), zero exactly when
// the robustness reaches the margin.
template <typename S>
S RobustnessLoss(const Program& program, const TraceT<S>& trace, const LossOptions& options,
                 int at) {
  RobustnessState<S> state;
  const S gap = options.margin - RobustnessOf(program, trace, options, at, &state);
  return gap > S(0.0) ? gap : S(0.0);
}

}  // namespace ltldmp::learn::ltl::internal
