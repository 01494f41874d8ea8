# sim/ — the world. Depends on Box2D, GLM, nlohmann-json only (no GL, ImGui or learning).
# Explicit source lists, one block per area so parallel work does not collide.

# Scenario model, JSON and island geometry (no Box2D needed).
set(SIM_SCENARIO_SOURCES
  scenario/scenario.cpp
  scenario/scenario_fields.cpp
  scenario/scenario_json.cpp
  scenario/geometry.cpp
  scenario/spawn.cpp
)

# Plumbing every reader and writer shares: atomic file writes, little-endian binary
# fields, CRC-32, the JSON nesting limit, close-name suggestions for messages.
set(SIM_IO_SOURCES
  io/atomic_file.cpp
  io/close_names.cpp
  io/crc32.cpp
)

# The Box2D arena and battle rules.
set(SIM_WORLD_SOURCES
  world/arena.cpp
  world/vec_env.cpp
  world/worker_pool.cpp
  world/flight.cpp
  world/sensing.cpp
  world/electronic_warfare.cpp
  world/combat.cpp
  world/capture.cpp
  world/rewards.cpp
  world/observation.cpp
  world/side_frame.cpp
  world/box2d_baseline.cpp
  world/episode.cpp
)

# Scripted policies: idle, random, rule-based expert (paper 3.3).
set(SIM_POLICY_SOURCES
  policy/policy.cpp
  policy/policy_rule.cpp
  policy/frequency_predictor.cpp
  policy/target_assignment.cpp
  policy/steering.cpp
)

# Recorder and .skyrep recordings (the files users call replays).
set(SIM_RECORDING_SOURCES
  recording/recording.cpp
  recording/recording_fields.cpp
)

add_library(skyisle_sim STATIC
  ${SIM_IO_SOURCES} ${SIM_SCENARIO_SOURCES} ${SIM_WORLD_SOURCES} ${SIM_POLICY_SOURCES} ${SIM_RECORDING_SOURCES})
target_compile_options(skyisle_sim PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(skyisle_sim PUBLIC box2d::box2d glm::glm nlohmann_json::nlohmann_json Threads::Threads)

# The scenario loader again under ASan/UBSan, for the bad-input test (tests/data/bad).
add_executable(scenario_check_asan ${SIM_IO_SOURCES} ${SIM_SCENARIO_SOURCES} scenario/scenario_check_main.cpp)
target_compile_options(scenario_check_asan PRIVATE ${SKYISLE_WARNINGS} -O1 -g
  -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
target_link_options(scenario_check_asan PRIVATE -fsanitize=address,undefined)
target_link_libraries(scenario_check_asan PRIVATE nlohmann_json::nlohmann_json)
