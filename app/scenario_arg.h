// app/scenario_arg.h — loading a scenario named on the command line, shared by
// every subcommand: all problems are printed as FILE: PATH: MESSAGE.
#pragma once
#include <string>

#include "sim/scenario/scenario.h"

namespace skyisle::app {

// Throws CliError listing every problem when the file does not load.
sim::Scenario load_scenario_or_throw(const std::string& path);

}  // namespace skyisle::app
