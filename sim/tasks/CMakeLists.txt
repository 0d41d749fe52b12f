# sim/tasks/: scenes, execution, metrics, demonstrator; sources join ltldmp_sim.
target_sources(ltldmp_sim PRIVATE
  demonstrator.cc
  episode.cc
  metrics.cc
  scene.cc
  scene_mjcf.cc
  scene_spec.cc
  stepped_episode.cc
  trajectory_io.cc)
