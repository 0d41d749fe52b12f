# Installs the build with `cmake --install --prefix` into a staging prefix, moves the whole
# prefix to a fresh folder outside the source and build trees (so nothing the install did not
# put there can be found: the data lookup of sim/data_dir.h goes up from the installed files,
# and the build tree's share/ltldmp is not above them), removes the staging prefix, and then
# from there, with LTLDMP_DATA_DIR unset and the working folder outside both trees:
#   - runs the installed `ltldmp demo` and `ltldmp sim --json` on the installed pour scene and
#     checks the counts (every ball accounted for, the episode completed, exit 0);
#   - imports the installed package (PYTHONPATH = the moved prefix's package folder only),
#     checks that it is the installed one, that ltldmp.sim.data_dir() is the moved prefix's,
#     and that ltldmp.sim.run_episode("scenes/pour.yaml") (found in the data folder) gives
#     the CLI's numbers, plus a quick use of the other parts;
#   - hides the moved prefix's models/ and checks that `ltldmp sim` then fails naming the
#     places it looked in (so the data came from the moved prefix and nowhere else).
# Also checks that the data folders of the source and build trees are not in the installed
# program or extension as text (a compiler may build a constant string from immediates, so
# the hidden-models step above is the check that holds in every case).
#   cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DPYTHONDIR=<LTLDMP_INSTALL_PYTHONDIR>
#         -DPYTHON=<python3> -P install_test.cmake
foreach(var BUILD SOURCE PYTHONDIR PYTHON)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(IS_ABSOLUTE "${PYTHONDIR}")
  message(FATAL_ERROR "install_test.cmake: PYTHONDIR must be relative to the prefix, got ${PYTHONDIR}")
endif()

# A fresh folder under the system's temporary folder, outside both trees.
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(temp "$ENV{TMPDIR}")
else()
  set(temp "/tmp")
endif()
string(RANDOM LENGTH 10 suffix)
file(REAL_PATH "${temp}" temp)
set(work "${temp}/ltldmp_install_test_${suffix}")
file(REAL_PATH "${BUILD}" build_real)
file(REAL_PATH "${SOURCE}" source_real)
foreach(tree "${build_real}" "${source_real}")
  string(FIND "${work}/" "${tree}/" at)
  if(at EQUAL 0)
    message(FATAL_ERROR "install_test.cmake: the scratch folder ${work} is inside ${tree}; set "
                        "TMPDIR to a folder outside the source and build trees")
  endif()
endforeach()
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
message("scratch folder: ${work} (left behind if the test fails)")

# Runs a command in the scratch folder with LTLDMP_DATA_DIR unset and only `pythonpath` on
# PYTHONPATH; sets <prefix>_status, <prefix>_output (stdout) and <prefix>_error (stderr).
function(run prefix pythonpath)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=LTLDMP_DATA_DIR --unset=DESTDIR
                          "PYTHONPATH=${pythonpath}" PYTHONDONTWRITEBYTECODE=1 ${ARGN}
                  WORKING_DIRECTORY "${work}"
                  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE error)
  set(${prefix}_status "${status}" PARENT_SCOPE)
  set(${prefix}_output "${output}" PARENT_SCOPE)
  set(${prefix}_error "${error}" PARENT_SCOPE)
endfunction()

# ---- install into the staging prefix, then move it ----
set(staged "${work}/staged")
run(install "" "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${staged}")
if(NOT install_status EQUAL 0)
  message(FATAL_ERROR "cmake --install --prefix ${staged} failed (${install_status}):\n${install_output}${install_error}")
endif()
set(installed
  bin/ltldmp
  share/ltldmp/scenes/pour.xml share/ltldmp/scenes/pour.yaml
  share/ltldmp/scenes/reach.xml share/ltldmp/scenes/reach.yaml
  share/ltldmp/models/pr2/pr2.urdf
  ${PYTHONDIR}/ltldmp/__init__.py ${PYTHONDIR}/ltldmp/sim.py)
foreach(file IN LISTS installed)
  if(NOT EXISTS "${staged}/${file}")
    message(FATAL_ERROR "no ${file} under the prefix ${staged} after the install:\n${install_output}")
  endif()
endforeach()
file(GLOB extension "${staged}/${PYTHONDIR}/ltldmp/_ltldmp*.so")
if(NOT extension)
  message(FATAL_ERROR "no ${PYTHONDIR}/ltldmp/_ltldmp*.so under ${staged}:\n${install_output}")
endif()
foreach(binary "${staged}/bin/ltldmp" ${extension})
  foreach(path "${source_real}/scenes" "${source_real}/models" "${build_real}/share")
    string(REGEX REPLACE "([][+.*()^$?|\\])" "\\\\\\1" pattern "${path}")
    file(STRINGS "${binary}" hits REGEX "${pattern}")
    if(hits)
      message(FATAL_ERROR "${binary} holds the path ${path}: ${hits}")
    endif()
  endforeach()
endforeach()

set(prefix "${work}/moved/prefix")
file(MAKE_DIRECTORY "${work}/moved")
file(RENAME "${staged}" "${prefix}")
if(EXISTS "${staged}")
  message(FATAL_ERROR "the staging prefix ${staged} is still there after the move")
endif()
set(program "${prefix}/bin/ltldmp")
set(site "${prefix}/${PYTHONDIR}")
set(scene "${prefix}/share/ltldmp/scenes/pour.yaml")

# ---- the installed program ----
run(demo "" "${program}" demo --scene "${scene}" --seed 5 --out "${work}/demo.csv")
if(NOT demo_status EQUAL 0)
  message(FATAL_ERROR "the installed `ltldmp demo` failed (${demo_status}):\n${demo_output}${demo_error}")
endif()
run(sim "" "${program}" sim --scene "${scene}" --trajectory "${work}/demo.csv" --seed 5 --json)
if(NOT sim_status EQUAL 0)
  message(FATAL_ERROR "the installed `ltldmp sim` failed (${sim_status}):\n${sim_output}${sim_error}")
endif()
string(JSON total GET "${sim_output}" balls_total)
string(JSON in_container GET "${sim_output}" balls_in_container)
string(JSON spilled GET "${sim_output}" balls_spilled)
string(JSON in_cup GET "${sim_output}" balls_in_cup)
string(JSON completed GET "${sim_output}" completed)
math(EXPR counted "${in_container} + ${spilled} + ${in_cup}")
if(NOT total EQUAL 100 OR NOT counted EQUAL total OR NOT completed STREQUAL "ON")
  message(FATAL_ERROR "the installed `ltldmp sim`: expected 100 balls, each in the container, "
                      "spilled or in the cup, and a completed episode, got ${sim_output}")
endif()
message("installed ltldmp sim: ${in_container} of ${total} balls in the container, ${spilled} spilled")

# ---- the installed Python package ----
set(check [=[
import json, os, sys
import numpy as np
import ltldmp
site, data, cli_json = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2]), sys.argv[3]
assert os.path.realpath(ltldmp.__file__).startswith(site + os.sep), ltldmp.__file__
assert os.path.realpath(ltldmp._ltldmp.__file__).startswith(site + os.sep), ltldmp._ltldmp.__file__
assert os.path.realpath(ltldmp.sim.data_dir()) == data, (ltldmp.sim.data_dir(), data)
assert not os.path.exists("scenes"), "the working folder must not hold scenes/"
cli = json.loads(cli_json)
r = ltldmp.sim.run_episode("scenes/pour.yaml", seed=5)
for key, value in cli.items():
    if key not in ("wall_seconds", "realtime_factor"):
        assert r[key] == value, (key, r[key], value)
f = ltldmp.Formula("G(norm(p - o)^2 >= 0.1)", signals={"p": 2}, constants={"o": 2})
e = f.evaluate(p=np.zeros((10, 2)), o=np.full(2, 0.1), grad=True)
assert not e.satisfied and e.grad["p"].shape == (10, 2)
assert ltldmp.dmp.Dmp(basis=5).rollout(np.zeros(2), np.ones(2), np.zeros((5, 2)), T=20).shape == (20, 2)
demo = ltldmp.sim.demonstration("scenes/reach.yaml", seed=1)
assert demo.shape[1] == 6 and callable(ltldmp.run) and ltldmp.sim.PourEnv.observation_shape == (15,)
print(f"installed ltldmp imported from {os.path.dirname(ltldmp.__file__)}: run_episode gives "
      f"the CLI's {r['balls_spilled']} spilled of {r['balls_total']}")
]=])
run(python "${site}" "${PYTHON}" -c "${check}" "${site}" "${prefix}/share/ltldmp" "${sim_output}")
message("${python_output}${python_error}")
if(NOT python_status EQUAL 0)
  message(FATAL_ERROR "the installed Python package failed (${python_status})")
endif()

# ---- without its models/, the moved install finds no data anywhere ----
file(RENAME "${prefix}/share/ltldmp/models" "${prefix}/share/ltldmp/models.hidden")
run(hidden "" "${program}" sim --scene "${scene}" --trajectory "${work}/demo.csv" --seed 5 --json)
set(expected "ltldmp's data (scenes/ and models/) not found: LTLDMP_DATA_DIR is not set")
string(FIND "${hidden_error}" "${expected}" at_message)
string(FIND "${hidden_error}" "${prefix}/share/ltldmp, " at_prefix)
if(NOT hidden_status EQUAL 1 OR at_message EQUAL -1 OR at_prefix EQUAL -1)
  message(FATAL_ERROR "without ${prefix}/share/ltldmp/models, `ltldmp sim`: expected exit 1 and "
                      "an error naming ${prefix}/share/ltldmp, got exit ${hidden_status}:\n"
                      "${hidden_output}${hidden_error}")
endif()

file(REMOVE_RECURSE "${work}")
message("the install moved to another folder works on its own")
