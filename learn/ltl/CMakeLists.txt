target_sources(ltldmp_learn PRIVATE
  ast.cc
  parser.cc
  compile.cc
  boolean.cc
  forward.cc
  adjoint.cc
  evaluate.cc
  robustness_adjoint.cc
)
