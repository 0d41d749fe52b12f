# ltldmp::render: off-screen rendering of MuJoCo scenes through OSMesa, PNG frames, MP4 video
# through the ffmpeg program, colour+depth perception, and videos of simulated episodes.
add_library(ltldmp_render
  episode_video.cc
  osmesa_context.cc
  perception.cc
  png.cc
  renderer.cc
  video_writer.cc)
add_library(ltldmp::render ALIAS ltldmp_render)
target_link_libraries(ltldmp_render PUBLIC ltldmp::base ltldmp::sim PRIVATE PkgConfig::OSMesa PNG::PNG)
target_compile_definitions(ltldmp_render PRIVATE LTLDMP_FFMPEG="${LTLDMP_FFMPEG}")
ltldmp_target_defaults(ltldmp_render)
# Also linked into the Python extension module: position-independent, and without semantic
# interposition so the inlining (and every floating-point result) is that of the non-PIC build.
set_target_properties(ltldmp_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_render PRIVATE -fno-semantic-interposition)

# ltldmp::figures: the paper's figures through cairo; needs no simulator.
add_subdirectory(figures)
