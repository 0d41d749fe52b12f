#include "learn/ltl/forward.h"

#include "learn/ltl/soft_loss_impl.h"

namespace ltldmp::learn::ltl {
namespace internal {

void ComputeRanges(const NodeList& list, int length, int at, std::vector<Range>* ranges) {
  ranges->assign(list.nodes.size(), Range{});
  auto add = [&](int node, long long lo, long long hi) {
    if (lo > hi || lo > length - 1) return;
    Range& range = (*ranges)[node];
    const int l = static_cast<int>(lo), h = static_cast<int>(std::min<long long>(hi, length - 1));
    if (range.empty()) {
      range = Range{l, h};
    } else {
      range.lo = std::min(range.lo, l);
      range.hi = std::max(range.hi, h);
    }
  };
  add(list.root, at, at);
  // Parents come after their children: walk from the root down.
  for (int id = static_cast<int>(list.nodes.size()) - 1; id >= 0; --id) {
    const Range range = (*ranges)[id];
    if (range.empty()) continue;
    const FormulaNode& node = list.nodes[id];
    switch (node.kind) {
      case NodeKind::kNext:
      case NodeKind::kWeakNext:
        add(node.children[0], range.lo + 1LL, range.hi + 1LL);
        break;
      case NodeKind::kAlways:
      case NodeKind::kEventually:
        add(node.children[0], range.lo + static_cast<long long>(node.window.lo),
            WindowEnd(range.hi, node.window, length));
        break;
      case NodeKind::kUntil:
      case NodeKind::kRelease: {
        const int end = WindowEnd(range.hi, node.window, length);
        add(node.children[0], range.lo, end - 1LL);
        add(node.children[1], range.lo + static_cast<long long>(node.window.lo), end);
        break;
      }
      default:
        for (int child : node.children) add(child, range.lo, range.hi);
    }
  }
}

template void EvaluateTerms<double>(const Program&, const Trace&, int, std::vector<Values<double>>*);
template double ForwardLoss<double>(const Program&, const Trace&, const LossOptions&, double,
                                    double, int, ForwardState<double>*);

}  // namespace internal

template double SoftLoss<double>(const CompiledFormula&, const Trace&, const LossOptions&, int);

}  // namespace ltldmp::learn::ltl
