# Tests of render/: off-screen context, MuJoCo renders, video, PNG, perception, episode videos.
# ffprobe (from the ffmpeg package) checks the frame count, size and duration of written videos.
find_program(LTLDMP_FFPROBE ffprobe)
if(NOT LTLDMP_FFPROBE)
  message(FATAL_ERROR "the render tests need ffprobe; on Debian 12: apt-get install ffmpeg")
endif()
add_executable(ltldmp_render_test
  episode_video_test.cc
  osmesa_context_test.cc
  perception_test.cc
  png_test.cc
  renderer_test.cc
  video_writer_test.cc)
target_link_libraries(ltldmp_render_test PRIVATE ltldmp::render GTest::gmock GTest::gtest_main)
target_compile_definitions(ltldmp_render_test PRIVATE LTLDMP_FFPROBE="${LTLDMP_FFPROBE}")
ltldmp_target_defaults(ltldmp_render_test)
gtest_discover_tests(ltldmp_render_test TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)
