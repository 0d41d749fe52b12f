#pragma once
// The Boolean verdict of a formula as written (not its negation normal form), straight from
// the finite-trace semantics of docs/ltl.md; the reference the losses are tested against.
// Internal to learn/ltl: use Evaluator::Satisfied.

#include <cstdint>
#include <vector>

#include "learn/ltl/forward_impl.h"

namespace ltldmp::learn::ltl::internal {

// Whether the semantic program holds at sample `at`, given term values over the whole
// trace. `memo` is scratch space (reused between calls).
bool Holds(const Program& program, const std::vector<Values<double>>& terms, int length, int at,
           std::vector<std::vector<int8_t>>* memo);

}  // namespace ltldmp::learn::ltl::internal
