// app/main.cpp — the `skyisle` executable: wires the subcommands together.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "app/commands.h"

int main(int argc, char** argv) {
  using namespace skyisle::app;
  CLI::App app{"skyisle — multi-UAV island-capture battles: author, simulate, train, render"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("skyisle ") + SKYISLE_VERSION);
  CommandResult result;
  add_validate_command(app, result);
  add_simulate_command(app, result);
  add_replay_command(app, result);
  CLI::App* bench = add_bench_command(app, result);
  add_bench_render_command(*bench, result);
  add_bench_train_command(*bench, result);
  add_train_command(app, result);
  add_eval_command(app, result);
  add_policy_command(app, result);
  add_bench_ui_command(*bench, result);
  add_render_command(app, result);
  add_edit_command(app, result);
  add_gui_command(app, result);
  add_experiment_command(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const CliError& e) {
    std::fprintf(stderr, "skyisle: %s\n", e.what());
    return e.code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skyisle: error: %s\n", e.what());
    return 1;
  }
  return result.exit_code;
}
