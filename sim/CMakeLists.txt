# ltldmp::sim: the PR-2 in MuJoCo (issue 4). For now an interface target that carries the
# simulator's dependencies, so that configuration already proves they are installed.
add_library(ltldmp_sim INTERFACE)
add_library(ltldmp::sim ALIAS ltldmp_sim)
target_link_libraries(ltldmp_sim INTERFACE mujoco::mujoco urdfdom::urdfdom_model Eigen3::Eigen)
