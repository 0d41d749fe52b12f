# ltldmp::render: off-screen rendering, video and camera-based perception (issue 5). For now an
# interface target that carries the renderer's dependencies.
add_library(ltldmp_render INTERFACE)
add_library(ltldmp::render ALIAS ltldmp_render)
target_link_libraries(ltldmp_render INTERFACE ltldmp::sim PkgConfig::OSMesa)

# ltldmp::figures: the paper's figures through cairo; needs no simulator.
add_subdirectory(figures)
