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
  # `train`: recipes, warnings for keys without effect, the config reference (tests/cli/train_cli_test.sh).
  foreach(case recipe recipe_errors warning config_reference)
    add_test(NAME cli_train_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_cli_test.sh $<TARGET_FILE:skyisle>
                     ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/train_${case} ${case})
    set_tests_properties(cli_train_${case} PROPERTIES TIMEOUT 300)
  endforeach()
  # Every command's --help shows an example and cites only the repository's own documents.
  add_test(NAME cli_help_examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help_cli_test.sh $<TARGET_FILE:skyisle>)
endif()
