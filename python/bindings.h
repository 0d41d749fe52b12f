#pragma once
// The parts of the ltldmp extension module, each binding one C++ library area.

#include <pybind11/pybind11.h>

namespace ltldmp::python {

void BindLtl(pybind11::module_& m);  // Formula, Evaluation, FormulaError
void BindDmp(pybind11::module_& m);  // the dmp submodule

}  // namespace ltldmp::python
