#include "experiments/let_constant.h"

#include <stdexcept>
#include <unordered_set>

#include "base/input_error.h"
#include "base/parse_number.h"

namespace ltldmp::experiments {

LetConstant ParseLetConstant(std::string_view argument) {
  const std::string where = "--let '" + std::string(argument) + "': ";
  const size_t equals = argument.find('=');
  if (equals == std::string_view::npos) {
    throw base::InputError(where + "expected NAME=v1,v2,... (e.g. o2=0.5,0.5), got no '='");
  }
  LetConstant constant;
  constant.name = std::string(argument.substr(0, equals));
  if (!base::IsIdentifier(constant.name)) {
    throw base::InputError(where +
                           "expected a NAME before '=' (a letter or '_' followed by "
                           "letters, digits or '_'), got '" +
                           constant.name + "'");
  }
  std::string_view rest = argument.substr(equals + 1);
  for (int index = 1;; ++index) {
    const size_t comma = rest.find(',');
    // Spaces after commas are common in quoted arguments ("o2=0.5, 0.5").
    std::string_view text = rest.substr(0, comma);
    while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
    while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
    double value = 0;
    const std::string problem = base::ParseFiniteNumber(text, &value);
    if (!problem.empty()) {
      throw base::InputError(where + "value " + std::to_string(index) + ": " + problem);
    }
    constant.values.push_back(value);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return constant;
}

void AddLetConstants(const std::vector<LetConstant>& constants, const std::string& trace_source,
                     TraceData* data) {
  // Check everything first so that a failure leaves `data` as it was.
  std::unordered_set<std::string> seen;
  for (const LetConstant& constant : constants) {
    if (data->signature.FindSignal(constant.name)) {
      throw base::InputError("--let " + constant.name +
                             ": expected a name that is not a "
                             "signal of the trace, got '" +
                             constant.name + "', a signal (column) of " + trace_source);
    }
    if (data->signature.FindConstant(constant.name)) {
      throw base::InputError("--let " + constant.name + ": expected a new name, got '" +
                             constant.name + "', already a constant");
    }
    if (!seen.insert(constant.name).second) {
      throw base::InputError("--let " + constant.name +
                             ": expected each constant name once, got '" + constant.name +
                             "' twice");
    }
  }
  for (const LetConstant& constant : constants) {
    data->signature.AddConstant(constant.name, static_cast<int>(constant.values.size()));
    data->trace.constants.emplace_back(Eigen::Map<const Eigen::VectorXd>(
        constant.values.data(), static_cast<Eigen::Index>(constant.values.size())));
  }
}

}  // namespace ltldmp::experiments
