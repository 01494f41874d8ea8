// tests/fuzz/fuzz_scenario_arena.cpp — libFuzzer harness for scenario -> arena: a
// scenario that `validate` accepts must build an Arena, spawn both teams and
// step (sim/world/arena.h) without a crash, an assertion, a sanitizer report or an
// exception. Input: the scenario JSON, optionally after 8 bytes of episode seed
// (taken when the input does not start with '{', so plain scenario files seed it).
// A few steps with every unit flying straight at full throttle and, on odd
// seeds, attacking: enough to reach sensing, combat and capture code.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "sim/world/arena.h"
#include "sim/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uint64_t seed = 0;
  if (size >= 8 && data[0] != '{') {
    std::memcpy(&seed, data, 8);
    data += 8;
    size -= 8;
  }
  const skyisle::sim::ScenarioLoad load =
      skyisle::sim::parse_scenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  if (!load.scenario) return 0;
  skyisle::sim::Arena arena(*load.scenario);
  arena.reset(seed);
  std::vector<skyisle::sim::UavAction> actions(static_cast<size_t>(arena.num_uavs()));
  for (auto& a : actions) {
    a.thrust = 1.0f;
    a.radar = 1;
    a.attack = static_cast<int16_t>(seed & 1);
  }
  for (int step = 0; step < 16; ++step) arena.step(actions);   // a no-op once the episode is over
  return 0;
}
