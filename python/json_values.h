#pragma once
// experiments::JsonValue (the one JSON writer's values) as Python objects: exactly what
// json.loads makes of the text FormatJson writes, so a dict from the package equals the parsed
// line of the command that prints it.

#include <pybind11/pybind11.h>

#include "experiments/json_output.h"

namespace ltldmp::python {

/// None, bool, int, float (a non-finite double is None, as FormatJson writes null), str, list
/// or dict (members in order).
pybind11::object ToPython(const experiments::JsonValue& value);

}  // namespace ltldmp::python
