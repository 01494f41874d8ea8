#include "app/scenario_arg.h"

#include "app/commands.h"

namespace skyisle::app {

sim::Scenario load_scenario_or_throw(const std::string& path) {
  sim::ScenarioLoad load = sim::load_scenario_file(path);
  if (load.scenario) return *load.scenario;
  std::string msg = "cannot load scenario (" + std::to_string(load.problems.size()) + " problem" +
                    (load.problems.size() == 1 ? "" : "s") + "):";
  for (const auto& p : load.problems) msg += "\n  " + sim::format_problem(path, p);
  throw CliError(msg);
}

}  // namespace skyisle::app
