# ltldmp::sim: the PR-2 in MuJoCo. Plain Eigen trajectories in, metrics out; never
# includes learn/. Subfolders add their sources to this one library:
#   robot/  the PR-2 model generated from models/pr2 (URDF -> MJCF) and damped-least-squares IK
#   tasks/  the pour and reach scenes, trajectory execution, task metrics, scripted demonstrator
add_library(ltldmp_sim mjcf_writer.cc mujoco_model.cc)
add_library(ltldmp::sim ALIAS ltldmp_sim)
target_include_directories(ltldmp_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltldmp_sim PUBLIC ltldmp::base mujoco::mujoco Eigen3::Eigen
                                 PRIVATE urdfdom::urdfdom_model)
target_compile_definitions(ltldmp_sim PUBLIC
  LTLDMP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  LTLDMP_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
ltldmp_target_defaults(ltldmp_sim)
# Also linked into the Python extension module: position-independent, and without semantic
# interposition so the inlining (and every floating-point result) is that of the non-PIC build.
set_target_properties(ltldmp_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_sim PRIVATE -fno-semantic-interposition)

add_subdirectory(robot)
add_subdirectory(tasks)
