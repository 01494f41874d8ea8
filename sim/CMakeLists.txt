# sim/ — the world. Depends on Box2D, GLM, nlohmann-json only (no GL, ImGui or learning).
# Explicit source lists, one block per area so parallel work does not collide.

# Scenario model, JSON and island geometry (no Box2D needed).
set(SIM_SCENARIO_SOURCES
  scenario.cpp
  scenario_fields.cpp
  scenario_json.cpp
  geometry.cpp
  spawn.cpp
  atomic_file.cpp
  close_names.cpp
)

# The Box2D arena and battle rules.
set(SIM_WORLD_SOURCES
  arena.cpp
  vec_env.cpp
  worker_pool.cpp
  flight.cpp
  sensing.cpp
  electronic_warfare.cpp
  combat.cpp
  capture.cpp
  rewards.cpp
  observation.cpp
  side_frame.cpp
  box2d_baseline.cpp
  episode.cpp
)

# Scripted policies: idle, random, rule-based expert (paper 3.3).
set(SIM_POLICY_SOURCES
  policy.cpp
  policy_rule.cpp
  frequency_predictor.cpp
  target_assignment.cpp
  steering.cpp
)

# Recorder and .skyrep recordings (the files users call replays).
set(SIM_RECORDING_SOURCES
  recording.cpp
  recording_fields.cpp
  crc32.cpp
)

add_library(skyisle_sim STATIC
  ${SIM_SCENARIO_SOURCES} ${SIM_WORLD_SOURCES} ${SIM_POLICY_SOURCES} ${SIM_RECORDING_SOURCES})
target_compile_options(skyisle_sim PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(skyisle_sim PUBLIC box2d::box2d glm::glm nlohmann_json::nlohmann_json Threads::Threads)

# The scenario loader again under ASan/UBSan, for the bad-input test (tests/data/bad).
add_executable(scenario_check_asan ${SIM_SCENARIO_SOURCES} scenario_check_main.cpp)
target_compile_options(scenario_check_asan PRIVATE ${SKYISLE_WARNINGS} -O1 -g
  -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
target_link_options(scenario_check_asan PRIVATE -fsanitize=address,undefined)
target_link_libraries(scenario_check_asan PRIVATE nlohmann_json::nlohmann_json)
