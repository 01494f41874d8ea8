// sim/scenario/scenario_check_main.cpp — loads each scenario file given and prints every
// problem as "FILE: PATH: MESSAGE". Built with ASan/UBSan (scenario_check_asan)
// so tests/sim/check_bad_scenarios.sh can prove that broken input fails cleanly.
#include <cstdio>
#include <exception>

#include "sim/scenario/scenario.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.json...\n", argv[0]);
    return 2;
  }
  int status = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const skyisle::sim::ScenarioLoad load = skyisle::sim::load_scenario_file(argv[i]);
      if (load.problems.empty()) {
        std::printf("%s: ok\n", argv[i]);
        continue;
      }
      status = 1;
      for (const auto& p : load.problems) std::printf("%s\n", skyisle::sim::format_problem(argv[i], p).c_str());
    }
  } catch (const std::exception& e) {
    // load_scenario_file promises not to throw; reaching this is a bug to report.
    std::fprintf(stderr, "scenario_check: unexpected exception: %s\n", e.what());
    return 3;
  }
  return status;
}
