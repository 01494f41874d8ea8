// sim/policy/policy.h — scripted policies that choose one side's actions from what that
// side knows: `idle`, `random` and the rule-based expert of paper 3.3.
// A policy reads own units from WorldState and enemies only through the team's
// picture (WorldState::tracks[team]), never the enemies' true state.
#pragma once
#include <memory>
#include <span>
#include <string>

#include "sim/world/arena.h"

namespace skyisle::sim {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual const char* name() const = 0;
  // Called at the start of each episode.
  virtual void reset(const Arena& arena, int team, uint64_t seed) = 0;
  // Writes team_size(team) actions for `team`'s units (dead units: anything).
  virtual void act(const Arena& arena, int team, std::span<UavAction> out) = 0;
};

// "idle", "random", "rule". Returns nullptr for an unknown name.
std::unique_ptr<Policy> make_policy(const std::string& name);
// Names accepted by make_policy, for help texts and error messages.
const char* scripted_policy_names();

}  // namespace skyisle::sim
