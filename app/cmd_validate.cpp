// app/cmd_validate.cpp — `skyisle validate FILE...`: loads and validates each
// scenario, printing "FILE: ok (name, NvM, K islands)" or every problem as
// "FILE: PATH: MESSAGE" (docs/scenario-reference.md). Exit 0 when all files are
// valid, 1 otherwise.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_fields.h"

namespace skyisle::app {

namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  bool reference = false;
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
  cmd->add_option("files", opt->files, "scenario JSON files");
  cmd->add_flag("--reference", opt->reference,
                "Print the reference of every scenario field (docs/scenario-reference.md) and exit");
  cmd->footer("Example: skyisle validate scenarios/default.json");
  cmd->callback([opt, &result] {
    if (opt->reference) {
      std::fputs(sim::scenario_reference_markdown().c_str(), stdout);
      result.exit_code = 0;
      return;
    }
    if (opt->files.empty()) throw CliError("validate: no scenario files given (or --reference)", 2);
    result.exit_code = run_validate(*opt);
  });
}

}  // namespace skyisle::app
