target_sources(ltldmp_learn PRIVATE
  dmp.cc
)
