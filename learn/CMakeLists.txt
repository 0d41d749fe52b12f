# ltldmp::learn: the method (temporal-logic loss, DMPs, network, training, refinement).
# Depends on base/, Eigen and Ceres only: never on MuJoCo, rendering or YAML. Each subfolder adds
# its sources to this one library.
add_library(ltldmp_learn)
add_library(ltldmp::learn ALIAS ltldmp_learn)
target_include_directories(ltldmp_learn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltldmp_learn PUBLIC ltldmp::base Eigen3::Eigen Ceres::ceres)
ltldmp_target_defaults(ltldmp_learn)
# Also linked into the Python extension module, a shared object, so position-independent;
# -fno-semantic-interposition keeps the inlining (and so every floating-point result) of the
# non-PIC build, since no one interposes our functions.
set_target_properties(ltldmp_learn PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_learn PRIVATE -fno-semantic-interposition)

add_subdirectory(ltl)
add_subdirectory(dmp)
add_subdirectory(nn)
add_subdirectory(demos)
add_subdirectory(train)
