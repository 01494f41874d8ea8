# Tests for render/. Headless: OSMesa needs no display and no GPU.
set(RENDER_TESTS
  test_palette.cpp
  test_camera.cpp
  test_scene.cpp
  test_png_writer.cpp
  test_image_compare.cpp
  test_video_writer.cpp
  test_replay_renderer.cpp
  test_reward_tally.cpp
  test_snapshots.cpp
)
add_executable(render_tests ${RENDER_TESTS})
target_compile_options(render_tests PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(render_tests PRIVATE skyisle_render GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  SKYISLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  SKYISLE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../golden"
  SKYISLE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios"
  SKYISLE_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/render_test_output")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

# Writes the committed replay fixtures (see make_render_fixtures.cpp for the command).
add_executable(render_fixture_gen make_render_fixtures.cpp)
target_compile_options(render_fixture_gen PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(render_fixture_gen PRIVATE skyisle_sim)
