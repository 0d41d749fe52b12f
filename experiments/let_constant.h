#pragma once
// The `--let NAME=v1,v2,...` command-line argument: a named constant (an object position, a
// goal) that a formula may use next to the trace's signals. A constant with n values has
// dimension n, so `--let o2=0.5,0.5` is a 2-D point and `--let limit=0.1` a scalar.

#include <string>
#include <string_view>
#include <vector>

#include "base/input_error.h"
#include "experiments/trace_csv.h"

namespace ltldmp::experiments {

struct LetConstant {
  std::string name;
  std::vector<double> values;  // dimension = values.size() >= 1
};

// Parses "NAME=v1,v2,...". Throws base::InputError naming the argument when '=' is
// missing, NAME is not an identifier (a letter or '_' followed by letters, digits or '_'), a
// value is empty or not a number, or a value is NaN or infinite.
LetConstant ParseLetConstant(std::string_view argument);

// Adds the constants to `data`: to its signature (in order) and their values to
// data->trace.constants. Throws base::InputError, before changing `data`, when a name is
// already a signal of the trace (`trace_source` names the trace in the message) or is given
// twice.
void AddLetConstants(const std::vector<LetConstant>& constants, const std::string& trace_source,
                     TraceData* data);

}  // namespace ltldmp::experiments
