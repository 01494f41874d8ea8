# tests/cli — end-to-end tests of `skyisle simulate`, `eval` and `policy` on the
# runs they train themselves (one ctest per case of eval_cli_test.sh).
if(TARGET skyisle)
  foreach(case same_battle eval_json record_numbering blue_maddpg blue_checkpoint scenario_from_checkpoint
               policy_export policy_act_errors bad_checkpoints)
    add_test(NAME cli_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_cli_test.sh $<TARGET_FILE:skyisle>
                     ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${case} ${case})
    set_tests_properties(cli_${case} PROPERTIES TIMEOUT 300)
  endforeach()
  # `validate` and `edit` (tests/cli/scenario_cli_test.sh).
  foreach(case validate_ranges validate_reference edit_usage edit_video)
    add_test(NAME cli_scenario_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenario_cli_test.sh $<TARGET_FILE:skyisle>
                     ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scenario_${case} ${case})
    set_tests_properties(cli_scenario_${case} PROPERTIES TIMEOUT 300)
  endforeach()
  # `bench render` as README.md and its --help show it, tiny (tests/cli/bench_render_cli_test.sh).
  add_test(NAME cli_bench_render
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_render_cli_test.sh $<TARGET_FILE:skyisle> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/bench_render)
  set_tests_properties(cli_bench_render PROPERTIES TIMEOUT 120)
  # The editor opens, draws, edits and closes every scenario the JSON reader
  # accepts, however out of range, at every window size (tests/cli/editor_extremes_test.sh).
  add_test(NAME cli_editor_extremes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor_extremes_test.sh $<TARGET_FILE:skyisle> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_editor_extremes PROPERTIES TIMEOUT 600)
  # Every command's --help shows an example and cites only the repository's own documents.
  add_test(NAME cli_help_examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help_cli_test.sh $<TARGET_FILE:skyisle>)
endif()
