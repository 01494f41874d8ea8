# app/ — the `skyisle` executable: CLI subcommands (and, later, the ImGui panels).
set(APP_SOURCES
  main.cpp
  scenario_arg.cpp
  cmd_validate.cpp
  cmd_simulate.cpp
  cmd_replay.cpp
  cmd_bench.cpp
)
add_executable(skyisle ${APP_SOURCES})
target_compile_options(skyisle PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(skyisle PRIVATE skyisle_sim CLI11::CLI11)
