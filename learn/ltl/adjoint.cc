#include "learn/ltl/adjoint.h"

#include <cmath>

namespace ltldmp::learn::ltl::internal {
namespace {

// d result / d x_i of SoftExtremum(x, n) given its (normalised) result. With gamma 0 the
// (sub)gradient goes to the first extremum, the one SoftExtremum returns.
void ExtremumWeights(const double* x, int n, double result, double gamma,
                     SoftNormalization normalization, int sign, double* weights) {
  if (n == 0) return;
  if (gamma == 0 || n == 1) {
    int best = 0;
    for (int i = 1; i < n; ++i) {
      if (sign > 0 ? x[i] > x[best] : x[i] < x[best]) best = i;
    }
    for (int i = 0; i < n; ++i) weights[i] = i == best ? 1.0 : 0.0;
    return;
  }
  const double raw = result - MeanShift(gamma, n, normalization, sign);
  for (int i = 0; i < n; ++i) weights[i] = std::exp(sign * (x[i] - raw) / gamma);
}

// d r / d a and d r / d b of r = SoftPair(a, b).
void PairWeights(double a, double b, double r, double gamma, int sign, double* wa, double* wb) {
  if (gamma == 0) {
    const bool b_wins = sign > 0 ? b > a : b < a;
    *wa = b_wins ? 0.0 : 1.0;
    *wb = b_wins ? 1.0 : 0.0;
    return;
  }
  *wa = std::exp(sign * (a - r) / gamma);
  *wb = std::exp(sign * (b - r) / gamma);
}

// Adds v to component c of a T x dim adjoint at sample t (a scalar collects every component).
inline void Add(Values<double>* bar, int t, int c, double v) {
  (*bar)(t, bar->cols() == 1 ? 0 : c) += v;
}

void AtomBackward(NodeKind kind, const Values<double>& a, const Values<double>& b, int t,
                  double margin, double bar, Values<double>* bar_a, Values<double>* bar_b) {
  const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
  switch (kind) {
    case NodeKind::kLessEqual:
    case NodeKind::kLess:
      for (int c = 0; c < dim; ++c) {
        if (At(a, t, c) - At(b, t, c) + margin > 0) {
          Add(bar_a, t, c, bar);
          Add(bar_b, t, c, -bar);
        }
      }
      return;
    case NodeKind::kGreaterEqual:
    case NodeKind::kGreater:
      for (int c = 0; c < dim; ++c) {
        if (At(b, t, c) - At(a, t, c) + margin > 0) {
          Add(bar_a, t, c, -bar);
          Add(bar_b, t, c, bar);
        }
      }
      return;
    case NodeKind::kEqual: {
      if (dim == 1) {
        const double diff = a(t, 0) - b(t, 0);
        const double s = diff > 0 ? 1.0 : diff < 0 ? -1.0 : 0.0;
        (*bar_a)(t, 0) += bar * s;
        (*bar_b)(t, 0) -= bar * s;
        return;
      }
      const double norm = SafeNorm<double>(dim, [&](int c) { return At(a, t, c) - At(b, t, c); });
      if (norm == 0) return;
      for (int c = 0; c < dim; ++c) {
        const double v = bar * (At(a, t, c) - At(b, t, c)) / norm;
        Add(bar_a, t, c, v);
        Add(bar_b, t, c, -v);
      }
      return;
    }
    default:  // != and constants have zero gradient.
      return;
  }
}

// The adjoints of a + b, a - b, a * b and a / b (node.kind; a scalar broadcasts).
void ArithmeticBackward(const TermNode& node, int length, const Values<double>& a,
                        const Values<double>& b, const Values<double>& bar, Values<double>* bar_a,
                        Values<double>* bar_b) {
  for (int c = 0; c < node.dim; ++c) {
    for (int t = 0; t < length; ++t) {
      const double g = bar(t, c);
      if (g == 0) continue;
      const double x = At(a, t, c), y = At(b, t, c);
      switch (node.kind) {
        case TermKind::kAdd:
          Add(bar_a, t, c, g);
          Add(bar_b, t, c, g);
          break;
        case TermKind::kSub:
          Add(bar_a, t, c, g);
          Add(bar_b, t, c, -g);
          break;
        case TermKind::kMul:
          Add(bar_a, t, c, g * y);
          Add(bar_b, t, c, g * x);
          break;
        default:
          Add(bar_a, t, c, g / y);
          Add(bar_b, t, c, -g * x / (y * y));
          break;
      }
    }
  }
}

// The adjoints of out = dist(a, b), zero where the distance is 0.
void DistBackward(int length, const Values<double>& out, const Values<double>& a,
                  const Values<double>& b, const Values<double>& bar, Values<double>* bar_a,
                  Values<double>* bar_b) {
  const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
  for (int t = 0; t < length; ++t) {
    if (!(out(t, 0) > 0) || bar(t, 0) == 0) continue;
    const double scale = bar(t, 0) / out(t, 0);
    for (int c = 0; c < dim; ++c) {
      const double v = scale * (At(a, t, c) - At(b, t, c));
      Add(bar_a, t, c, v);
      Add(bar_b, t, c, -v);
    }
  }
}

// Sizes and zeroes the adjoints for a trace of `length` samples and grows the scratch
// buffers to the widest node (a window of the trace, or a conjunction's children).
void PrepareAdjoint(const Program& program, int length, AdjointState* state) {
  const NodeList& list = program.nnf;
  state->nodes.resize(list.nodes.size());
  for (auto& bar : state->nodes) bar.assign(length, 0.0);
  state->terms.resize(program.terms.size());
  for (size_t k = 0; k < program.terms.size(); ++k) {
    state->terms[k].setZero(length, program.terms[k].dim);
  }
  auto grow = [&](std::vector<double>* buffer, size_t size) {
    if (buffer->size() < size) buffer->resize(size);
  };
  size_t width = static_cast<size_t>(length) + 1;
  for (const FormulaNode& node : list.nodes) width = std::max(width, node.children.size());
  grow(&state->weights, width);
  grow(&state->buffer_a, width);
  grow(&state->buffer_b, width);
  grow(&state->buffer_c, width);
  grow(&state->buffer_d, width);
}

// One node's share of the backward pass over the formula: pushes d loss / d node value (`bar`,
// over the samples `range`) to its children's adjoints, or for an atom to its terms' adjoints.
// One method per kind of node.
class NodeBackward {
 public:
  NodeBackward(const LossOptions& options, const ForwardState<double>& forward, AdjointState* state,
               int id, const FormulaNode& node)
      : options_(options),
        forward_(forward),
        state_(state),
        id_(id),
        node_(node),
        range_(forward.ranges[id]),
        length_(forward.length),
        gamma_(options.gamma),
        normalization_(options.normalization),
        bar_(state->nodes[id]),
        value_(forward.values[id]),
        weights_(state->weights.data()) {}

  void Run() {
    if (range_.empty()) return;
    switch (node_.kind) {
      case NodeKind::kLess:
      case NodeKind::kLessEqual:
      case NodeKind::kEqual:
      case NodeKind::kNotEqual:
      case NodeKind::kGreaterEqual:
      case NodeKind::kGreater:
        Atom();
        break;
      case NodeKind::kAnd:
      case NodeKind::kOr:
        Junction(node_.kind == NodeKind::kAnd ? 1 : -1);
        break;
      case NodeKind::kNext:
      case NodeKind::kWeakNext:
        Next();
        break;
      case NodeKind::kAlways:
      case NodeKind::kEventually: {
        const int sign = node_.kind == NodeKind::kAlways ? 1 : -1;
        if (!node_.window.bounded() && range_.size() > 1) {
          UnboundedTemporal(sign);
        } else {
          WindowedTemporal(sign);
        }
        break;
      }
      case NodeKind::kUntil:
      case NodeKind::kRelease:
        Until(node_.kind == NodeKind::kUntil ? -1 : 1);
        break;
      default:  // kTrue, kFalse
        break;
    }
  }

 private:
  std::vector<double>& child_bar(int i) const { return state_->nodes[node_.children[i]]; }
  const std::vector<double>& child_value(int i) const { return forward_.values[node_.children[i]]; }

  void Atom() {
    for (int t = range_.lo; t <= range_.hi; ++t) {
      if (bar_[t] == 0) continue;
      AtomBackward(node_.kind, forward_.terms[node_.lhs], forward_.terms[node_.rhs], t,
                   options_.margin, bar_[t], &state_->terms[node_.lhs], &state_->terms[node_.rhs]);
    }
  }

  // And (sign 1: soft max of the children's losses) and Or (sign -1: soft min) at each sample.
  void Junction(int sign) {
    const int n = static_cast<int>(node_.children.size());
    double* x = state_->buffer_a.data();
    for (int t = range_.lo; t <= range_.hi; ++t) {
      if (bar_[t] == 0) continue;
      for (int i = 0; i < n; ++i) x[i] = child_value(i)[t];
      ExtremumWeights(x, n, value_[t], gamma_, normalization_, sign, weights_);
      for (int i = 0; i < n; ++i) child_bar(i)[t] += bar_[t] * weights_[i];
    }
  }

  void Next() {
    for (int t = range_.lo; t <= range_.hi; ++t) {
      if (t + 1 < length_) child_bar(0)[t + 1] += bar_[t];
    }
  }

  // Always (sign 1) or Eventually (-1) to the end of the trace: back through
  // suffix[t] = SoftPair(x[t], suffix[t + 1]).
  void UnboundedTemporal(int sign) {
    const std::vector<double>& x = child_value(0);
    std::vector<double>& x_bar = child_bar(0);
    const std::vector<double>& suffix = forward_.suffix[id_];
    double* suffix_bar = state_->buffer_a.data();
    std::fill(suffix_bar, suffix_bar + length_, 0.0);
    for (int t = range_.lo; t <= range_.hi; ++t) suffix_bar[t] = bar_[t];
    for (int t = range_.lo; t < length_ - 1; ++t) {
      if (suffix_bar[t] == 0) continue;
      double wx, wr;
      PairWeights(x[t], suffix[t + 1], suffix[t], gamma_, sign, &wx, &wr);
      x_bar[t] += suffix_bar[t] * wx;
      suffix_bar[t + 1] += suffix_bar[t] * wr;
    }
    x_bar[length_ - 1] += suffix_bar[length_ - 1];
  }

  // Always (sign 1) or Eventually (-1) over a window: one soft extremum per sample.
  void WindowedTemporal(int sign) {
    const std::vector<double>& x = child_value(0);
    std::vector<double>& x_bar = child_bar(0);
    for (int t = range_.lo; t <= range_.hi; ++t) {
      if (bar_[t] == 0) continue;
      const long long from = static_cast<long long>(t) + node_.window.lo;
      const int to = WindowEnd(t, node_.window, length_);
      if (from > to) continue;
      const int n = to - static_cast<int>(from) + 1;
      ExtremumWeights(&x[from], n, value_[t], gamma_, normalization_, sign, weights_);
      for (int i = 0; i < n; ++i) x_bar[from + i] += bar_[t] * weights_[i];
    }
  }

  // Until (outer -1): soft min over k of the soft max of g[k] and f[t, k); Release (outer 1):
  // the mirror image.
  void Until(int outer) {
    const int inner = -outer;
    const std::vector<double>& f = child_value(0);
    const std::vector<double>& g = child_value(1);
    std::vector<double>& f_bar = child_bar(0);
    std::vector<double>& g_bar = child_bar(1);
    double* prefix = state_->buffer_a.data();  // prefix[k]: soft extremum of f[t, k)
    double* prefix_bar = state_->buffer_b.data();
    double* inner_value = state_->buffer_c.data();  // normalised inner value at k
    double* inner_raw = state_->buffer_d.data();    // the same before normalisation
    for (int t = range_.lo; t <= range_.hi; ++t) {
      if (bar_[t] == 0) continue;
      const long long from = static_cast<long long>(t) + node_.window.lo;
      const int to = WindowEnd(t, node_.window, length_);
      if (from > to) continue;
      // Recompute the forward pass for this t (O(T) memory instead of O(T^2)).
      for (int k = t; k <= to; ++k) {
        if (k > t) prefix[k] = k == t + 1 ? f[t] : SoftPair(prefix[k - 1], f[k - 1], gamma_, inner);
        if (k >= from) {
          inner_raw[k] = k == t ? g[k] : SoftPair(g[k], prefix[k], gamma_, inner);
          inner_value[k] = inner_raw[k] + MeanShift(gamma_, k - t + 1, normalization_, inner);
        }
        prefix_bar[k] = 0.0;
      }
      const int n = to - static_cast<int>(from) + 1;
      ExtremumWeights(&inner_value[from], n, value_[t], gamma_, normalization_, outer, weights_);
      for (int k = to; k >= t; --k) {
        if (k >= from) {
          const double inner_bar = bar_[t] * weights_[k - from];
          if (k == t) {
            g_bar[k] += inner_bar;
          } else {
            double wg, wp;
            PairWeights(g[k], prefix[k], inner_raw[k], gamma_, inner, &wg, &wp);
            g_bar[k] += inner_bar * wg;
            prefix_bar[k] += inner_bar * wp;
          }
        }
        if (k == t + 1) {
          f_bar[t] += prefix_bar[k];
        } else if (k > t + 1) {
          double wp, wf;
          PairWeights(prefix[k - 1], f[k - 1], prefix[k], gamma_, inner, &wp, &wf);
          prefix_bar[k - 1] += prefix_bar[k] * wp;
          f_bar[k - 1] += prefix_bar[k] * wf;
        }
      }
    }
  }

  const LossOptions& options_;
  const ForwardState<double>& forward_;
  AdjointState* state_;
  const int id_;
  const FormulaNode& node_;
  const Range range_;
  const int length_;
  const double gamma_;
  const SoftNormalization normalization_;
  const std::vector<double>& bar_;
  const std::vector<double>& value_;
  double* weights_;
};

}  // namespace

void TermsBackward(const Program& program, const std::vector<Values<double>>& values, int length,
                   std::vector<Values<double>>* bars, Trace* gradient) {
  for (int k = static_cast<int>(program.terms.size()) - 1; k >= 0; --k) {
    const TermNode& node = program.terms[k];
    const Values<double>& bar = (*bars)[k];
    if (node.kind == TermKind::kNumber || node.kind == TermKind::kVector) continue;
    if (node.kind == TermKind::kName) {
      if (node.is_signal) {
        gradient->signals[node.slot] += bar;
      } else {
        gradient->constants[node.slot] += bar.colwise().sum().transpose();
      }
      continue;
    }
    const Values<double>& out = values[k];
    const Values<double>& a = values[node.args[0]];
    Values<double>& bar_a = (*bars)[node.args[0]];
    switch (node.kind) {
      case TermKind::kIndex:
      case TermKind::kSlice:
        bar_a.middleCols(node.first, node.dim) += bar;
        break;
      case TermKind::kAdd:
      case TermKind::kSub:
      case TermKind::kMul:
      case TermKind::kDiv:
        ArithmeticBackward(node, length, a, values[node.args[1]], bar, &bar_a,
                           &(*bars)[node.args[1]]);
        break;
      case TermKind::kNeg:
        bar_a -= bar;
        break;
      case TermKind::kPow: {
        const double e = node.numbers[0];
        if (e == 0) break;
        if (e == 2.0) {
          bar_a.array() += 2.0 * bar.array() * a.array();
        } else {
          bar_a.array() += e * bar.array() * a.array().pow(e - 1.0);
        }
        break;
      }
      case TermKind::kNorm:
        for (int t = 0; t < length; ++t) {
          if (out(t, 0) > 0) bar_a.row(t) += (bar(t, 0) / out(t, 0)) * a.row(t);
        }
        break;
      case TermKind::kAbs:
        bar_a.array() += bar.array() * a.array().sign();
        break;
      case TermKind::kSqrt:
        bar_a.array() += (out.array() > 0).select(0.5 * bar.array() / out.array(), 0.0);
        break;
      case TermKind::kDot: {
        const Values<double>& b = values[node.args[1]];
        Values<double>& bar_b = (*bars)[node.args[1]];
        bar_a += bar.col(0).asDiagonal() * b;
        bar_b += bar.col(0).asDiagonal() * a;
        break;
      }
      case TermKind::kDist:
        DistBackward(length, out, a, values[node.args[1]], bar, &bar_a, &(*bars)[node.args[1]]);
        break;
      case TermKind::kDiff:
        for (int t = 1; t < length; ++t) {
          bar_a.row(t) += bar.row(t);
          bar_a.row(t - 1) -= bar.row(t);
        }
        break;
      default:
        break;
    }
  }
}

void Backward(const Program& program, const LossOptions& options,
              const ForwardState<double>& forward, int at, AdjointState* state, Trace* gradient) {
  const NodeList& list = program.nnf;
  PrepareAdjoint(program, forward.length, state);
  state->nodes[list.root][at] = 1.0;
  for (int id = static_cast<int>(list.nodes.size()) - 1; id >= 0; --id) {
    NodeBackward(options, forward, state, id, list.nodes[id]).Run();
  }
  TermsBackward(program, forward.terms, forward.length, &state->terms, gradient);
}

}  // namespace ltldmp::learn::ltl::internal
