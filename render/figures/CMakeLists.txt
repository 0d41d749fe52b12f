# ltldmp::figures: the paper's figures (PNG, SVG, PDF) through cairo. Takes plain data structs;
# depends on neither MuJoCo nor learn/ nor experiments/.
add_library(ltldmp_figures
  # The plotting layer (plot.h), one job per file.
  axes.cc
  axes_drawing.cc
  checks.cc
  draw.cc
  figure.cc
  figure_layout.cc
  figure_output.cc
  legend.cc
  ranges.cc
  series_drawing.cc
  ticks.cc
  # The paper's figures on top of it (figures.h).
  figures.cc
)
add_library(ltldmp::figures ALIAS ltldmp_figures)
target_include_directories(ltldmp_figures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltldmp_figures PUBLIC PkgConfig::Cairo Eigen3::Eigen PRIVATE ltldmp::base)
ltldmp_target_defaults(ltldmp_figures)
# Also linked into the Python extension module: position-independent, and without semantic
# interposition so the inlining (and every floating-point result) is that of the non-PIC build.
set_target_properties(ltldmp_figures PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_figures PRIVATE -fno-semantic-interposition)

# Renders every figure with made-up data into examples/ (run by hand, not by the tests).
add_executable(ltldmp_figures_examples examples/make_examples.cc)
target_link_libraries(ltldmp_figures_examples PRIVATE ltldmp::figures)
target_compile_definitions(ltldmp_figures_examples PRIVATE
  LTLDMP_FIGURES_EXAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/examples")
ltldmp_target_defaults(ltldmp_figures_examples)
