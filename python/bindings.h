#pragma once
// The parts of the ltldmp extension module, each binding one C++ library area.

#include <pybind11/pybind11.h>

namespace ltldmp::python {

void BindLtl(pybind11::module_& m);  // Formula, Evaluation, FormulaError
void BindDmp(pybind11::module_& m);  // the dmp submodule
void BindSim(pybind11::module_& m);  // the sim submodule: episodes, demonstrations, _Episode
void BindRun(pybind11::module_& m);  // _run_experiment (`ltldmp run`)

}  // namespace ltldmp::python
