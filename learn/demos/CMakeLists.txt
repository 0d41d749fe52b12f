# learn/demos: 2-D demonstration curves, scenes, the four tasks' generators and the authors'
# demo folder format. Eigen only.
target_sources(ltldmp_learn PRIVATE
  curves.cc
  scene.cc
  tasks.cc
  demo_folder.cc
)
