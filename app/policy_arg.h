// app/policy_arg.h — one side's policy named on the command line (`--red`,
// `--blue` of simulate and eval), the same words everywhere:
//   idle | random | rule     the scripted policies (sim/policy/policy.h, paper 3.3)
//   maddpg                   the co-trained blue side stored in the evaluated
//                            checkpoint (eval), an error naming the file when
//                            the checkpoint has none
//   PATH.safetensors | DIR   a checkpoint, run folder or exported policy file:
//                            its red actors fly this side; on blue they fly
//                            through the side-symmetric frame (sim/world/side_frame.h)
#pragma once
#include <memory>
#include <string>

#include "rl/checkpoint.h"
#include "rl/opponents.h"
#include "sim/world/arena.h"
#include "sim/policy/policy.h"

namespace skyisle::app {

// The shared factory (rl/opponents.h); this file adds the command line's words and messages.
using SidePolicy = rl::SidePolicy;

// `option` ("--blue") prefixes errors; `evaluated` is the checkpoint whose blue
// side `maddpg` means (empty: `maddpg` is refused). Throws CliError.
SidePolicy make_side_policy(const std::string& arg, int team, const sim::Arena& arena,
                            const std::string& option, const std::string& evaluated = {});

// Loads `path` (file or run folder) for `side`, turning CheckpointError into CliError.
rl::LoadedPolicy load_policy_or_throw(const std::string& path, const std::string& side,
                                      const std::string& option);

}  // namespace skyisle::app
