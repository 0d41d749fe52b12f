#include "learn/ltl/robustness_adjoint.h"

#include <cmath>

#include "learn/ltl/adjoint.h"

namespace ltldmp::learn::ltl::internal {
namespace {

// Adds v to component c of a T x dim adjoint at sample t (a scalar collects every component).
inline void AddAt(Values<double>* bar, int t, int c, double v) {
  (*bar)(t, bar->cols() == 1 ? 0 : c) += v;
}

class NodeBackward {
 public:
  NodeBackward(const SemanticsSpec& spec, const RobustnessState<double>& forward,
               RobustnessAdjoint* state)
      : spec_(spec), forward_(forward), state_(state) {}

  void Run(const FormulaNode& node, int id) {
    const Range range = forward_.ranges[id];
    const std::vector<double>& bar = state_->nodes[id];
    for (int t = range.lo; t <= range.hi; ++t) {
      if (bar[t] == 0 || !std::isfinite(forward_.values[id][t])) continue;
      Sample(node, t, bar[t]);
    }
  }

 private:
  const std::vector<double>& Child(const FormulaNode& node, int i) const {
    return forward_.values[node.children[i]];
  }
  std::vector<double>& ChildBar(const FormulaNode& node, int i) {
    return state_->nodes[node.children[i]];
  }

  // Partials of combining n values (copied to args) by `sign` (+1 conjunction, -1
  // disjunction, 0 temporal disjunction), left in state_->partials.
  void Partials(int n, int sign) {
    std::vector<double>& args = state_->args;
    state_->partials.resize(std::max<size_t>(state_->partials.size(), static_cast<size_t>(n)));
    if (sign == 0) {
      TemporalDisjunction(spec_, args.data(), n, state_->partials.data());
    } else {
      Combine(spec_, args.data(), n, sign, state_->partials.data());
    }
  }

  void Sample(const FormulaNode& node, int t, double bar) {
    const int length = forward_.length;
    std::vector<double>& args = state_->args;
    switch (node.kind) {
      case NodeKind::kLess:
      case NodeKind::kLessEqual:
      case NodeKind::kEqual:
      case NodeKind::kNotEqual:
      case NodeKind::kGreaterEqual:
      case NodeKind::kGreater:
        Atom(node, t, bar);
        break;
      case NodeKind::kAnd:
      case NodeKind::kOr: {
        const int n = static_cast<int>(node.children.size());
        for (int i = 0; i < n; ++i) args[i] = Child(node, i)[t];
        Partials(n, node.kind == NodeKind::kAnd ? 1 : -1);
        for (int i = 0; i < n; ++i) ChildBar(node, i)[t] += bar * state_->partials[i];
        break;
      }
      case NodeKind::kNext:
      case NodeKind::kWeakNext:
        if (t + 1 < length) ChildBar(node, 0)[t + 1] += bar;
        break;
      case NodeKind::kAlways:
      case NodeKind::kEventually: {
        const long long from = static_cast<long long>(t) + node.window.lo;
        const int to = WindowEnd(t, node.window, length);
        if (from > to) break;
        const int n = to - static_cast<int>(from) + 1;
        const std::vector<double>& x = Child(node, 0);
        for (int i = 0; i < n; ++i) args[i] = x[from + i];
        Partials(n, node.kind == NodeKind::kAlways ? 1 : 0);
        std::vector<double>& child_bar = ChildBar(node, 0);
        for (int i = 0; i < n; ++i) child_bar[from + i] += bar * state_->partials[i];
        break;
      }
      case NodeKind::kUntil:
      case NodeKind::kRelease:
        Until(node, t, bar);
        break;
      default:
        break;
    }
  }

  // U: temporal disjunction over k of conj({g_k} + {f_j : t <= j < k}); R the mirror image.
  void Until(const FormulaNode& node, int t, double bar) {
    const int length = forward_.length;
    const long long from = static_cast<long long>(t) + node.window.lo;
    const int to = WindowEnd(t, node.window, length);
    if (from > to) return;
    const int sign = node.kind == NodeKind::kUntil ? 1 : -1;
    const std::vector<double>& f = Child(node, 0);
    const std::vector<double>& g = Child(node, 1);
    std::vector<double>& f_bar = ChildBar(node, 0);
    std::vector<double>& g_bar = ChildBar(node, 1);
    std::vector<double>& args = state_->args;
    const int count = static_cast<int>(to - from + 1);
    std::vector<double>& inner = state_->inner_values;
    inner.resize(count);
    for (int k = static_cast<int>(from); k <= to; ++k) {
      args[0] = g[k];
      for (int j = t; j < k; ++j) args[1 + j - t] = f[j];
      inner[k - from] = Combine(spec_, args.data(), 1 + k - t, sign, nullptr);
    }
    for (int i = 0; i < count; ++i) args[i] = inner[i];
    Partials(count, sign > 0 ? 0 : 1);
    std::vector<double>& outer_partials = state_->outer_partials;
    outer_partials.assign(state_->partials.begin(), state_->partials.begin() + count);
    for (int k = static_cast<int>(from); k <= to; ++k) {
      const double weight = bar * outer_partials[k - from];
      if (weight == 0 || !std::isfinite(inner[k - from])) continue;
      args[0] = g[k];
      for (int j = t; j < k; ++j) args[1 + j - t] = f[j];
      Partials(1 + k - t, sign);
      g_bar[k] += weight * state_->partials[0];
      for (int j = t; j < k; ++j) f_bar[j] += weight * state_->partials[1 + j - t];
    }
  }

  void Atom(const FormulaNode& node, int t, double bar) {
    const Values<double>& a = forward_.terms[node.lhs];
    const Values<double>& b = forward_.terms[node.rhs];
    Values<double>& bar_a = state_->terms[node.lhs];
    Values<double>& bar_b = state_->terms[node.rhs];
    const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
    double slope = 0;
    if (node.kind == NodeKind::kEqual || node.kind == NodeKind::kNotEqual) {
      double sum = 0;
      for (int c = 0; c < dim; ++c)
        sum += (At(a, t, c) - At(b, t, c)) * (At(a, t, c) - At(b, t, c));
      const double norm = std::sqrt(sum);
      const double sign = node.kind == NodeKind::kEqual ? -1.0 : 1.0;
      AtomMap(spec_, sign * norm, &slope);
      if (norm == 0 || slope == 0) return;
      for (int c = 0; c < dim; ++c) {
        const double v = bar * slope * sign * (At(a, t, c) - At(b, t, c)) / norm;
        AddAt(&bar_a, t, c, v);
        AddAt(&bar_b, t, c, -v);
      }
      return;
    }
    std::vector<double>& slopes = state_->slopes;
    std::vector<double>& args = state_->args;
    for (int c = 0; c < dim; ++c) {
      args[c] = AtomMap(spec_, OrderMargin(node.kind, At(a, t, c), At(b, t, c)), &slopes[c]);
    }
    Partials(dim, +1);
    // r_c = b_c - a_c for < and <=, a_c - b_c for > and >=.
    const double toward_a =
        node.kind == NodeKind::kLess || node.kind == NodeKind::kLessEqual ? -1.0 : 1.0;
    for (int c = 0; c < dim; ++c) {
      const double v = bar * state_->partials[c] * slopes[c] * toward_a;
      if (v == 0) continue;
      AddAt(&bar_a, t, c, v);
      AddAt(&bar_b, t, c, -v);
    }
  }

  const SemanticsSpec& spec_;
  const RobustnessState<double>& forward_;
  RobustnessAdjoint* state_;
};

}  // namespace

void RobustnessBackward(const Program& program, const SemanticsSpec& spec,
                        const RobustnessState<double>& forward, int at, double seed,
                        RobustnessAdjoint* state, Trace* gradient) {
  const NodeList& list = RobustnessNodes(program);
  const int length = forward.length;
  state->nodes.resize(list.nodes.size());
  for (auto& bar : state->nodes) bar.assign(length, 0.0);
  state->terms.resize(program.terms.size());
  for (size_t k = 0; k < program.terms.size(); ++k) {
    state->terms[k].setZero(forward.terms[k].rows(), forward.terms[k].cols());
  }
  const size_t widest = forward.outer.size();
  state->args.resize(widest);
  state->partials.resize(widest);
  state->slopes.resize(widest);
  state->nodes[list.root][at] = seed;
  NodeBackward backward(spec, forward, state);
  for (int id = static_cast<int>(list.nodes.size()) - 1; id >= 0; --id) {
    backward.Run(list.nodes[id], id);
  }
  TermsBackward(program, forward.terms, length, &state->terms, gradient);
}

}  // namespace ltldmp::learn::ltl::internal
