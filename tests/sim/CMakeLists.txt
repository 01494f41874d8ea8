# Tests for sim/. One block per area (scenario, world, policy, recording).

set(SIM_SCENARIO_TESTS
  test_geometry.cpp
  test_scenario.cpp
  test_scenario_json.cpp
  test_scenario_fields.cpp
  test_atomic_file.cpp
)
set(SIM_WORLD_TESTS
  test_flight.cpp
  test_sensing.cpp
  test_ew.cpp
  test_combat.cpp
  test_capture.cpp
  test_rewards.cpp
  test_observation.cpp
  test_observation_side_frame.cpp
  test_observation_mirror.cpp
  test_arena.cpp
  test_vec_env.cpp
  test_episode.cpp
)
set(SIM_POLICY_TESTS
  test_frequency_predictor.cpp
  test_policy_assignment.cpp
  test_policy.cpp
)
set(SIM_RECORDING_TESTS
  test_recording_format.cpp
  test_recording.cpp
  test_recording_fields.cpp
)

set(SIM_TESTS ${SIM_SCENARIO_TESTS} ${SIM_WORLD_TESTS} ${SIM_POLICY_TESTS} ${SIM_RECORDING_TESTS})
if(SIM_TESTS)
  add_executable(sim_tests ${SIM_TESTS})
  target_compile_options(sim_tests PRIVATE ${SKYISLE_WARNINGS})
  target_link_libraries(sim_tests PRIVATE skyisle_sim GTest::gtest_main)
  target_compile_definitions(sim_tests PRIVATE SKYISLE_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
  gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60)
endif()

# Every broken scenario in tests/data/bad fails cleanly under ASan/UBSan, and every
# shipped scenario validates (owner: scenario).
add_test(NAME scenario_check_bad_files
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_scenarios.sh $<TARGET_FILE:scenario_check_asan>
          ${CMAKE_SOURCE_DIR}/tests/data/bad ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_SOURCE_DIR}/tests/data/good)
