# ltldmp::learn: the method (temporal-logic loss; later DMPs, network, training, refinement).
# Depends on Eigen and Ceres only: never on MuJoCo, rendering or YAML.
add_library(ltldmp_learn
  ltl/ast.cc
  ltl/parser.cc
  ltl/compile.cc
  ltl/boolean.cc
  ltl/forward.cc
  ltl/adjoint.cc
  ltl/evaluate.cc
)
add_library(ltldmp::learn ALIAS ltldmp_learn)
target_include_directories(ltldmp_learn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltldmp_learn PUBLIC Eigen3::Eigen Ceres::ceres)
ltldmp_target_defaults(ltldmp_learn)
