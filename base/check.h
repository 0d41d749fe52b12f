#pragma once
// Invariant checks for programmer errors: conditions that no input can make false unless the
// code itself is wrong (an index out of range after validation, a size mismatch between two
// of our own arrays). They stay on in release builds, because a sweep that silently computes
// on a broken invariant produces a wrong table. A failed check prints the file, the line, the
// condition and, for the comparison forms, both values, then aborts.
//
// Bad user input (a malformed file, an unknown option) is never checked this way: it throws
// base::InputError (input_error.h) or a subclass with a message for the user.
//
//   LTLDMP_DEMAND(model != nullptr);
//   LTLDMP_DEMAND_EQ(weights.rows(), basis_count);   // prints both values on failure
//   LTLDMP_DEMAND_MSG(found, "no setting '" + name + "'");  // prints the detail on failure

#include <sstream>
#include <string>

namespace ltldmp::base::internal {

// Prints "ltldmp: internal error at FILE:LINE: check 'CONDITION' failed[: DETAIL]" to stderr
// and aborts.
[[noreturn]] void DemandFailed(const char* file, int line, const char* condition,
                               const std::string& detail);

template <typename A, typename B>
std::string DescribeValues(const A& a, const B& b) {
  std::ostringstream out;
  out << "left is " << a << ", right is " << b;
  return out.str();
}

}  // namespace ltldmp::base::internal

#define LTLDMP_DEMAND(condition)                                                         \
  do {                                                                                   \
    if (!(condition)) {                                                                  \
      ::ltldmp::base::internal::DemandFailed(__FILE__, __LINE__, #condition, {});        \
    }                                                                                    \
  } while (false)

// LTLDMP_DEMAND with a detail (a std::string expression, evaluated only on failure) for checks
// whose condition alone does not say what went wrong.
#define LTLDMP_DEMAND_MSG(condition, detail)                                            \
  do {                                                                                  \
    if (!(condition)) {                                                                 \
      ::ltldmp::base::internal::DemandFailed(__FILE__, __LINE__, #condition, (detail)); \
    }                                                                                   \
  } while (false)

#define LTLDMP_DEMAND_OP_(a, op, b)                                                        \
  do {                                                                                     \
    const auto& ltldmp_demand_a_ = (a);                                                    \
    const auto& ltldmp_demand_b_ = (b);                                                    \
    if (!(ltldmp_demand_a_ op ltldmp_demand_b_)) {                                         \
      ::ltldmp::base::internal::DemandFailed(                                              \
          __FILE__, __LINE__, #a " " #op " " #b,                                           \
          ::ltldmp::base::internal::DescribeValues(ltldmp_demand_a_, ltldmp_demand_b_));   \
    }                                                                                      \
  } while (false)

#define LTLDMP_DEMAND_EQ(a, b) LTLDMP_DEMAND_OP_(a, ==, b)
#define LTLDMP_DEMAND_NE(a, b) LTLDMP_DEMAND_OP_(a, !=, b)
#define LTLDMP_DEMAND_LT(a, b) LTLDMP_DEMAND_OP_(a, <, b)
#define LTLDMP_DEMAND_LE(a, b) LTLDMP_DEMAND_OP_(a, <=, b)
#define LTLDMP_DEMAND_GT(a, b) LTLDMP_DEMAND_OP_(a, >, b)
#define LTLDMP_DEMAND_GE(a, b) LTLDMP_DEMAND_OP_(a, >=, b)
