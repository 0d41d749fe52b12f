# Installs the build into a staging root (DESTDIR, so the absolute site-packages folder lands
# inside it), then imports ltldmp from there with PYTHONPATH pointing at it and checks that the
# installed package, not the build's, was imported and that its parts work.
#   cmake -DBUILD=<build dir> -DROOT=<staging dir> -DSITE=<LTLDMP_PYTHON_INSTALL_DIR>
#         -DPYTHON=<python3> -P install_test.cmake
foreach(var BUILD ROOT SITE PYTHON)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${ROOT}")
set(ENV{DESTDIR} "${ROOT}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD}"
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${status}):\n${output}")
endif()
unset(ENV{DESTDIR})
set(site "${ROOT}${SITE}")
if(NOT EXISTS "${site}/ltldmp/__init__.py")
  message(FATAL_ERROR "no ltldmp/__init__.py in ${site} after the install:\n${output}")
endif()
set(check [=[
import os, sys
import numpy as np
import ltldmp
site = os.path.realpath(sys.argv[1])
assert os.path.realpath(ltldmp.__file__).startswith(site), ltldmp.__file__
assert os.path.realpath(ltldmp._ltldmp.__file__).startswith(site), ltldmp._ltldmp.__file__
f = ltldmp.Formula("G(norm(p - o)^2 >= 0.1)", signals={"p": 2}, constants={"o": 2})
r = f.evaluate(p=np.zeros((10, 2)), o=np.full(2, 0.1), grad=True)
assert not r.satisfied and r.grad["p"].shape == (10, 2)
assert ltldmp.dmp.Dmp(basis=5).rollout(np.zeros(2), np.ones(2), np.zeros((5, 2)), T=20).shape == (20, 2)
demo = ltldmp.sim.demonstration("scenes/reach.yaml", seed=1)
assert demo.shape[1] == 6 and callable(ltldmp.run) and ltldmp.sim.PourEnv.observation_shape == (15,)
print("installed ltldmp imported from", os.path.dirname(ltldmp.__file__))
]=])
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${site}" PYTHONDONTWRITEBYTECODE=1
                        "${PYTHON}" -c "${check}" "${site}"
                WORKING_DIRECTORY "${ROOT}"
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
message("${output}")
if(NOT status EQUAL 0)
  message(FATAL_ERROR "importing the installed ltldmp failed (${status})")
endif()
