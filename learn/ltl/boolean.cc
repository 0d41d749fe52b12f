#include "learn/ltl/boolean.h"

namespace ltldmp::learn::ltl::internal {
namespace {

bool CompareHolds(NodeKind kind, const Values<double>& a, const Values<double>& b, int t) {
  const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
  bool all = true, any_differs = false;
  for (int c = 0; c < dim; ++c) {
    const double x = At(a, t, c), y = At(b, t, c);
    switch (kind) {
      case NodeKind::kLess: all = all && x < y; break;
      case NodeKind::kLessEqual: all = all && x <= y; break;
      case NodeKind::kGreaterEqual: all = all && x >= y; break;
      case NodeKind::kGreater: all = all && x > y; break;
      case NodeKind::kEqual: all = all && x == y; break;
      default: any_differs = any_differs || x != y; break;
    }
  }
  return kind == NodeKind::kNotEqual ? any_differs : all;
}

class Checker {
 public:
  Checker(const Program& program, const std::vector<Values<double>>& terms, int length,
          std::vector<std::vector<int8_t>>* memo)
      : list_(program.semantic), terms_(terms), length_(length), memo_(memo) {
    memo_->resize(list_.nodes.size());
    for (auto& row : *memo_) row.assign(length, -1);
  }

  bool At(int id, int t) {
    int8_t& cached = (*memo_)[id][t];
    if (cached < 0) {
      if (IsUnboundedTemporal(list_.nodes[id])) {
        FillUnbounded(id);
      } else {
        cached = Compute(id, t) ? 1 : 0;
      }
    }
    return (*memo_)[id][t] == 1;
  }

 private:
  static bool IsUnboundedTemporal(const FormulaNode& node) {
    switch (node.kind) {
      case NodeKind::kAlways:
      case NodeKind::kEventually:
      case NodeKind::kUntil:
      case NodeKind::kRelease:
        return !node.window.bounded();
      case NodeKind::kWeakUntil:
        return true;
      default:
        return false;
    }
  }

  // Unbounded operators at every sample in one backward sweep, O(T) instead of O(T^2), by
  // the finite-trace expansion laws that follow from the definitions in Compute:
  //   G f = f & WX G f,  F f = f | X F f,  f U g = g | (f & X(f U g)),
  //   f W g = g | (f & WX(f W g)),  f R g = g & (f | WX(f R g)).
  // Bounded windows go through Compute, which spells the definitions out; the tests check
  // both against an independent evaluator.
  void FillUnbounded(int id) {
    const FormulaNode& node = list_.nodes[id];
    std::vector<int8_t>& out = (*memo_)[id];
    const int f = node.children[0];
    const int g = node.children.size() > 1 ? node.children[1] : -1;
    bool next = false;  // the value at t + 1; past the end: true for weak, false for strong
    for (int t = length_ - 1; t >= 0; --t) {
      const bool last = t == length_ - 1;
      bool value = false;
      switch (node.kind) {
        case NodeKind::kAlways: value = At(f, t) && (last || next); break;
        case NodeKind::kEventually: value = At(f, t) || (!last && next); break;
        case NodeKind::kUntil: value = At(g, t) || (At(f, t) && !last && next); break;
        case NodeKind::kWeakUntil: value = At(g, t) || (At(f, t) && (last || next)); break;
        default: value = At(g, t) && (At(f, t) || last || next); break;  // kRelease
      }
      out[t] = value ? 1 : 0;
      next = value;
    }
  }

  bool Compute(int id, int t) {
    const FormulaNode& node = list_.nodes[id];
    const auto& kids = node.children;
    const int last = length_ - 1;
    const long long from = static_cast<long long>(t) + node.window.lo;
    const int to = WindowEnd(t, node.window, length_);
    switch (node.kind) {
      case NodeKind::kTrue: return true;
      case NodeKind::kFalse: return false;
      case NodeKind::kNot: return !At(kids[0], t);
      case NodeKind::kAnd:
        for (int child : kids) {
          if (!At(child, t)) return false;
        }
        return true;
      case NodeKind::kOr:
        for (int child : kids) {
          if (At(child, t)) return true;
        }
        return false;
      case NodeKind::kImplies: return !At(kids[0], t) || At(kids[1], t);
      case NodeKind::kNext: return t < last && At(kids[0], t + 1);
      case NodeKind::kWeakNext: return t == last || At(kids[0], t + 1);
      case NodeKind::kAlways:
        for (long long k = from; k <= to; ++k) {
          if (!At(kids[0], static_cast<int>(k))) return false;
        }
        return true;
      case NodeKind::kEventually:
        for (long long k = from; k <= to; ++k) {
          if (At(kids[0], static_cast<int>(k))) return true;
        }
        return false;
      case NodeKind::kUntil:
        return Until(kids[0], kids[1], t, from, to);
      case NodeKind::kWeakUntil: {
        if (Until(kids[0], kids[1], t, t, last)) return true;
        for (int k = t; k <= last; ++k) {
          if (!At(kids[0], k)) return false;
        }
        return true;
      }
      case NodeKind::kRelease: {
        // At every k of the window: g at k, or f at some j in [t, k).
        bool released = false;  // f at some j in [t, k)
        for (long long k = t; k <= to; ++k) {
          if (k >= from && !released && !At(kids[1], static_cast<int>(k))) return false;
          released = released || At(kids[0], static_cast<int>(k));
        }
        return true;
      }
      default:
        return CompareHolds(node.kind, terms_[node.lhs], terms_[node.rhs], t);
    }
  }

  // Some k in [from, to] with g at k and f at every j in [t, k). Scanning k upwards, f must
  // hold at k to go on, so the scan stops at the first sample where f fails.
  bool Until(int f, int g, int t, long long from, int to) {
    for (long long k = t; k <= to; ++k) {
      if (k >= from && At(g, static_cast<int>(k))) return true;
      if (!At(f, static_cast<int>(k))) return false;
    }
    return false;
  }

  const NodeList& list_;
  const std::vector<Values<double>>& terms_;
  int length_;
  std::vector<std::vector<int8_t>>* memo_;
};

}  // namespace

bool Holds(const Program& program, const std::vector<Values<double>>& terms, int length, int at,
           std::vector<std::vector<int8_t>>* memo) {
  return Checker(program, terms, length, memo).At(program.semantic.root, at);
}

}  // namespace ltldmp::learn::ltl::internal
