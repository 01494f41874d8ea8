// tests/fuzz/fuzz_scenario_json.cpp — libFuzzer harness for the scenario JSON
// reader (sim/scenario/scenario_json.cpp): any bytes either load or come back as problems,
// never a crash, a sanitizer report or an exception; a scenario that loads saves
// to canonical JSON that loads again to the same canonical JSON (docs/scenario-reference.md).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const skyisle::sim::ScenarioLoad load = skyisle::sim::parse_scenario(text, "fuzz.json");
  if (!load.scenario) {
    if (load.problems.empty()) {
      std::fprintf(stderr, "no scenario and no problem\n");
      std::abort();
    }
    return 0;
  }
  const std::string canon = skyisle::sim::scenario_to_json(*load.scenario);
  const skyisle::sim::ScenarioLoad again = skyisle::sim::parse_scenario(canon, "canonical.json");
  if (!again.scenario || skyisle::sim::scenario_to_json(*again.scenario) != canon) {
    std::fprintf(stderr, "load -> save -> load is not the identity:\n%s\n", canon.c_str());
    for (const auto& p : again.problems) std::fprintf(stderr, "  %s: %s\n", p.path.c_str(), p.message.c_str());
    std::abort();
  }
  return 0;
}
