# Tests for sim/. One block per area (scenario, world, policy, replay).

set(SIM_SCENARIO_TESTS
)
set(SIM_WORLD_TESTS
)
set(SIM_POLICY_TESTS
)
set(SIM_REPLAY_TESTS
)

set(SIM_TESTS ${SIM_SCENARIO_TESTS} ${SIM_WORLD_TESTS} ${SIM_POLICY_TESTS} ${SIM_REPLAY_TESTS})
if(SIM_TESTS)
  add_executable(sim_tests ${SIM_TESTS})
  target_compile_options(sim_tests PRIVATE ${SKYISLE_WARNINGS})
  target_link_libraries(sim_tests PRIVATE skyisle_sim GTest::gtest_main)
  target_compile_definitions(sim_tests PRIVATE SKYISLE_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
  gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60)
endif()
