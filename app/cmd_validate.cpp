// app/cmd_validate.cpp — `skyisle validate FILE...`: loads and validates each
// scenario, printing "FILE: ok (name, NvM, K islands)" or every problem as
// "FILE: PATH: MESSAGE" (SPEC 3). Exit 0 when all files are valid, 1 otherwise.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "sim/scenario.h"

namespace skyisle::app {

namespace {

struct ValidateOptions {
  std::vector<std::string> files;
};

int run_validate(const ValidateOptions& opt) {
  int exit_code = 0;
  for (const std::string& file : opt.files) {
    const sim::ScenarioLoad load = sim::load_scenario_file(file);
    if (!load.scenario) {
      exit_code = 1;
      for (const sim::Problem& p : load.problems) std::printf("%s\n", sim::format_problem(file, p).c_str());
      continue;
    }
    const sim::Scenario& s = *load.scenario;
    const size_t k = s.islands.size();
    std::printf("%s: ok (%s, %dv%d, %zu island%s)\n", file.c_str(), s.name.c_str(), s.red.size, s.blue.size, k,
                k == 1 ? "" : "s");
  }
  std::fflush(stdout);
  return exit_code;
}

}  // namespace

void add_validate_command(CLI::App& app, CommandResult& result) {
  auto opt = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Check scenario files and report every problem by JSON path");
  // No CLI::ExistingFile check: a missing file is reported like any other
  // problem ("FILE: cannot read file: ...") so one bad name does not hide the rest.
  cmd->add_option("files", opt->files, "scenario JSON files")->required();
  cmd->callback([opt, &result] { result.exit_code = run_validate(*opt); });
}

}  // namespace skyisle::app
