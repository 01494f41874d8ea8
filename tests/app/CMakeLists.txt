# tests for app/ (added with the module)
include(${CMAKE_CURRENT_SOURCE_DIR}/ui_tests.cmake)   # ui_tests (issue 5, app/ui)

# app_tests: statistics and the experiment runner/report (issue 6).
add_executable(app_tests
  test_statistics.cpp
  test_experiment.cpp
  ${CMAKE_SOURCE_DIR}/app/statistics.cpp
  ${CMAKE_SOURCE_DIR}/app/experiment_plan.cpp
  ${CMAKE_SOURCE_DIR}/app/experiment_runner.cpp
  ${CMAKE_SOURCE_DIR}/app/experiment_report.cpp
)
target_compile_options(app_tests PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(app_tests PRIVATE skyisle_rl skyisle_render GTest::gtest_main)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60)

# End to end: the smoke budget of every shipped plan trains, evaluates and reports.
foreach(plan table5 ablation shapes)
  add_test(NAME experiment_smoke_${plan}
    COMMAND ${CMAKE_COMMAND} -DSKYISLE=$<TARGET_FILE:skyisle> -DPLAN=${CMAKE_SOURCE_DIR}/experiments/${plan}.json
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/experiment_smoke/${plan} -P ${CMAKE_CURRENT_SOURCE_DIR}/experiment_smoke.cmake)
  set_tests_properties(experiment_smoke_${plan} PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)
endforeach()
