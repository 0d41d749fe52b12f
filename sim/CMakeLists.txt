# ltldmp::sim: the PR-2 in MuJoCo. Plain Eigen trajectories in, metrics out; never
# includes learn/. Here: data_dir.h (where the run-time data, scenes/ and models/, is found),
# the MJCF writer and the MuJoCo model handles. Subfolders add their sources to this one library:
#   robot/  the PR-2 model generated from models/pr2 (URDF -> MJCF) and damped-least-squares IK
#   tasks/  the pour and reach scenes, trajectory execution, task metrics, scripted demonstrator
add_library(ltldmp_sim data_dir.cc mjcf_writer.cc mujoco_model.cc)
add_library(ltldmp::sim ALIAS ltldmp_sim)
target_include_directories(ltldmp_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltldmp_sim PUBLIC ltldmp::base mujoco::mujoco Eigen3::Eigen
                                 PRIVATE urdfdom::urdfdom_model ${CMAKE_DL_LIBS})
ltldmp_target_defaults(ltldmp_sim)
# Also linked into the Python extension module: position-independent, and without semantic
# interposition so the inlining (and every floating-point result) is that of the non-PIC build.
set_target_properties(ltldmp_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_sim PRIVATE -fno-semantic-interposition)

add_subdirectory(robot)
add_subdirectory(tasks)

# The data read at run time (sim/data_dir.h). Installed into <prefix>/share/ltldmp: the scenes'
# MJCF parts and settings, and the PR-2's URDF (it names no meshes: primitive shapes only).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/scenes/" DESTINATION share/ltldmp/scenes
        FILES_MATCHING PATTERN "*.xml" PATTERN "*.yaml")
install(FILES "${PROJECT_SOURCE_DIR}/models/pr2/pr2.urdf" DESTINATION share/ltldmp/models/pr2)
# The same data folder in the build tree: <build>/share/ltldmp with links to the
# source folders, so what runs from the build tree (the program, the tests, the Python
# extension in <build>/python) finds the data of this checkout, and an edited scene is read
# without a rebuild. Links rather than copies: nothing in the build tree can go stale.
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/share/ltldmp")
foreach(folder scenes models)
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${folder}" "${PROJECT_BINARY_DIR}/share/ltldmp/${folder}"
       SYMBOLIC)
endforeach()
