// app/policy_arg.cpp — see policy_arg.h.
#include "app/policy_arg.h"

#include <filesystem>

#include "app/commands.h"

namespace skyisle::app {

rl::LoadedPolicy load_policy_or_throw(const std::string& path, const std::string& side,
                                      const std::string& option) {
  try {
    return rl::load_policy(path, side, 1);
  } catch (const rl::CheckpointError& e) {
    throw CliError(option.empty() ? std::string(e.what()) : option + ": " + e.what());
  }
}

SidePolicy make_side_policy(const std::string& arg, int team, const sim::Arena& arena,
                            const std::string& option, const std::string& evaluated) {
  if (SidePolicy sp = rl::scripted_side_policy(arg); sp.policy) return sp;
  std::string side = "red";
  std::string path = arg;
  if (arg == "maddpg") {
    if (team != 1 || evaluated.empty())
      throw CliError(option + ": 'maddpg' means the co-trained blue side of the evaluated checkpoint; "
                     "name a checkpoint, run folder or policy file here instead");
    path = evaluated;
    side = "blue";  // load_policy names the file when it has no trained blue side
  } else {
    std::error_code ec;
    if (!std::filesystem::exists(arg, ec))
      throw CliError(option + ": '" + arg + "' is neither a policy (" + sim::scripted_policy_names() +
                     (team == 1 ? ", maddpg" : "") + ") nor an existing checkpoint, run folder or policy file");
  }
  try {
    return rl::checkpoint_side_policy(path, side, team, arena,
                                      std::string("the ") + sim::team_name(team) + " side of this scenario");
  } catch (const rl::CheckpointError& e) {
    throw CliError(option.empty() ? std::string(e.what()) : option + ": " + e.what());
  }
}

}  // namespace skyisle::app
