# experiments/robot/: the PR-2 experiments; sources join ltldmp_experiments.
target_sources(ltldmp_experiments PRIVATE
  camera_inputs.cc
  robot_kind.cc
  robot_learning.cc
  robot_run.cc
)
target_sources(ltldmp_experiments PRIVATE scene_config.cc)
target_link_libraries(ltldmp_experiments PUBLIC ltldmp::sim ltldmp::render PRIVATE yaml-cpp)
