# ltldmp::render: off-screen rendering, video and figures (issue 5). For now an interface
# target that carries the renderer's dependencies.
add_library(ltldmp_render INTERFACE)
add_library(ltldmp::render ALIAS ltldmp_render)
target_link_libraries(ltldmp_render INTERFACE ltldmp::sim PkgConfig::OSMesa)
