// app/commands.h — every `skyisle` subcommand registers itself here.
// A command's callback reports failure by throwing CliError (message + exit
// code); main() prints it to stderr and exits non-zero. Library code never exits.
#pragma once
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace skyisle::app {

class CliError : public std::runtime_error {
 public:
  explicit CliError(const std::string& msg, int code = 1) : std::runtime_error(msg), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// Exit code a callback wants when it finished without throwing (e.g. validate
// with problems found returns 1 after printing them all).
struct CommandResult {
  int exit_code = 0;
};

void add_validate_command(CLI::App& app, CommandResult& result);   // cmd_validate.cpp
void add_simulate_command(CLI::App& app, CommandResult& result);   // cmd_simulate.cpp
void add_replay_command(CLI::App& app, CommandResult& result);     // cmd_replay.cpp
// `bench` and its `sim` subcommand; other modules add theirs to the returned parent.
CLI::App* add_bench_command(CLI::App& app, CommandResult& result); // cmd_bench.cpp
void add_edit_command(CLI::App& app, CommandResult& result);       // cmd_edit.cpp (app/ui)
void add_gui_command(CLI::App& app, CommandResult& result);        // cmd_gui.cpp (app/ui)
void add_bench_ui_command(CLI::App& bench, CommandResult& result); // cmd_bench_ui.cpp (app/ui)
void add_render_command(CLI::App& app, CommandResult& result);     // cmd_render.cpp
void add_bench_render_command(CLI::App& bench, CommandResult& result);  // cmd_bench_render.cpp
void add_train_command(CLI::App& app, CommandResult& result);      // cmd_train.cpp (rl)
void add_eval_command(CLI::App& app, CommandResult& result);       // cmd_eval.cpp (rl)
void add_policy_command(CLI::App& app, CommandResult& result);     // cmd_policy.cpp (rl)
void add_bench_train_command(CLI::App& bench, CommandResult& result);  // cmd_bench_train.cpp (rl)

void add_experiment_command(CLI::App& app, CommandResult& result); // cmd_experiment.cpp

}  // namespace skyisle::app
