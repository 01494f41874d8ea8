# tests/cli — end-to-end tests of the `skyisle` commands, one ctest per case of
# each script (SCRIPT SKYISLE_BIN SOURCE_DIR WORKDIR CASE; tests/cli/cli_lib.sh).
if(TARGET skyisle)
  # cli_cases(SCRIPT PREFIX CASE...): test PREFIXCASE runs SCRIPT's CASE in its own folder.
  function(cli_cases script prefix)
    foreach(case ${ARGN})
      add_test(NAME cli_${prefix}${case}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:skyisle>
                       ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${prefix}${case} ${case})
      set_tests_properties(cli_${prefix}${case} PROPERTIES TIMEOUT 300)
    endforeach()
  endfunction()
  # `simulate`, `eval` and `policy` on the runs they train themselves.
  cli_cases(eval_cli_test.sh "" same_battle eval_json record_numbering blue_maddpg blue_checkpoint
            scenario_from_checkpoint policy_export policy_act_errors bad_checkpoints)
  # `validate` and `edit`.
  cli_cases(scenario_cli_test.sh scenario_ validate_ranges validate_reference edit_usage edit_video)
  # `train`: recipes, the default recipe, warnings for keys without effect, checkpoint buffers, the config
  # reference, the refusal under ulimit -v / -d, a league run within its memory estimate.
  cli_cases(train_cli_test.sh train_ recipe recipe_errors warning default_recipe checkpoint_buffer config_reference
            memory_limit league_memory)
  # The figures assets/policies/README.md quotes reproduce (one seed, under a minute).
  add_test(NAME cli_readme_figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_figures_test.sh
                                           $<TARGET_FILE:skyisle> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_readme_figures PROPERTIES TIMEOUT 300)
  # `bench render` as README.md and its --help show it, tiny (tests/cli/bench_render_cli_test.sh).
  add_test(NAME cli_bench_render
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_render_cli_test.sh $<TARGET_FILE:skyisle> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/bench_render)
  set_tests_properties(cli_bench_render PROPERTIES TIMEOUT 120)
  # `bench train --algo mappo` prints its two figures, tiny; a bad --algo is refused (tests/cli/bench_train_cli_test.sh).
  add_test(NAME cli_bench_train_mappo
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_train_cli_test.sh $<TARGET_FILE:skyisle> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/bench_train)
  set_tests_properties(cli_bench_train_mappo PROPERTIES TIMEOUT 120)
  # The editor opens, draws, edits and closes every scenario the JSON reader
  # accepts, however out of range, at every window size (tests/cli/editor_extremes_test.sh).
  add_test(NAME cli_editor_extremes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor_extremes_test.sh $<TARGET_FILE:skyisle> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_editor_extremes PROPERTIES TIMEOUT 600)
  # Every command's --help shows an example and cites only the repository's own documents.
  add_test(NAME cli_help_examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help_cli_test.sh $<TARGET_FILE:skyisle>)
  # Every command quoted in README.md, docs/*.md and the --help examples runs, at small
  # sizes (tests/cli/doc_commands_test.py: its skip list, substitutions and fixtures).
  # doc_inventory fails on a quoted command that is neither runnable nor skip-listed;
  # the others run their source's commands, each in its own scratch folder.
  if(EXISTS /usr/bin/python3)
    set(SKYISLE_DOC_PYTHON /usr/bin/python3)  # the interpreter the Python module is built for
  else()
    find_package(Python3 COMPONENTS Interpreter REQUIRED)
    set(SKYISLE_DOC_PYTHON ${Python3_EXECUTABLE})
  endif()
  # PART or PART:K/N (the K-th of N shards of its blocks, so ctest -j spreads them).
  foreach(part inventory readme:0/2 readme:1/2 docs:0/2 docs:1/2 help:0/2 help:1/2 python)
    string(REGEX REPLACE ":([0-9]+)/[0-9]+$" "_\\1" name ${part})
    add_test(NAME doc_${name}
             COMMAND ${SKYISLE_DOC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands_test.py $<TARGET_FILE:skyisle>
                     ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/doc_${name} ${part})
    set_tests_properties(doc_${name} PROPERTIES LABELS doc TIMEOUT 600 SKIP_RETURN_CODE 77)
  endforeach()
endif()
