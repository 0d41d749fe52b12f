#pragma once
// The one place where the C++ libraries' exceptions become Python's (base/README.md, "Errors"),
// registered once for the whole module, so no binding catches and re-classifies on its own:
//   base::UsageError (a call the object's state does not allow)  -> RuntimeError
//   base::InputError and its other kinds (bad values, files)      -> ValueError
//   sim::MujocoError (the simulator could not build or run a scene) -> RuntimeError "MuJoCo: ..."
// Formula errors keep their own class, ltldmp.FormulaError (a ValueError with the column),
// raised where a formula is compiled (ltl_bindings.cc). Anything else takes pybind11's own
// translation (std::runtime_error -> RuntimeError, ...). Programmer errors are not exceptions:
// LTLDMP_DEMAND stops the process with its message.

#include <pybind11/pybind11.h>

namespace ltldmp::python {

void RegisterErrorTranslation();

}  // namespace ltldmp::python
