// The compiled part of the Python package `ltldmp` (python/ltldmp/__init__.py imports it as
// ltldmp._ltldmp). Everything here calls the same C++ libraries as the command line; there is
// no second implementation.

#include <pybind11/pybind11.h>

#include "base/build_info.h"
#include "python/bindings.h"
#include "python/errors.h"

PYBIND11_MODULE(_ltldmp, m) {
  m.doc() =
      "ltldmp's C++ core: temporal-logic losses, DMPs, the simulator and the experiment runner "
      "(see help(ltldmp)).";
  ltldmp::python::RegisterErrorTranslation();
  ltldmp::python::BindLtl(m);
  pybind11::module_ dmp = m.def_submodule("dmp", "Dynamic Movement Primitives.");
  ltldmp::python::BindDmp(dmp);
  pybind11::module_ sim = m.def_submodule("sim", "The MuJoCo pour and reach scenes.");
  ltldmp::python::BindSim(sim);
  ltldmp::python::BindRun(m);
  m.def(
      "build_info",
      [] {
        const ltldmp::base::BuildInfo& build = ltldmp::base::ThisBuild();
        pybind11::dict info;
        info["version"] = build.version;
        info["commit"] = build.commit;
        info["build"] = build.flags;
        info["cpu"] = ltldmp::base::CpuModel();
        return info;
      },
      "What made this module and what runs it, as `ltldmp --version` and the commit, build and "
      "cpu columns of every run record say: a dict with version, commit, build (compiler, build "
      "type, the flags that decide floating-point results) and cpu (the kernel's model name).");
}
