// rl/actor_policy.h — trained actors acting as a sim::Policy (decentralised
// execution, paper section 2 CTDE): each unit observes from its team's picture
// and its own actor picks the action deterministically (tanh, argmax). On team 1
// the observation is already in blue's mirrored frame and the action goes back
// through sim::to_world_action (sim/world/side_frame.h), so red's actors fly blue. Used by
// `eval`, by a frozen-checkpoint blue side and as a behaviour-cloning expert.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "rl/env_adapter.h"
#include "rl/maddpg.h"
#include "sim/policy/policy.h"

namespace skyisle::rl {

// The learning agents of one team: per unit, its observation size and heads.
struct TeamSpec {
  int team = 0;
  sim::ActionLayout action_layout;
  std::vector<sim::UavType> types;     // per unit
  std::vector<HeadLayout> heads;       // per unit
  std::vector<AgentSpec> agents;       // per unit (obs_dim, continuous, discrete sizes)
  std::vector<EntitySlots> slots;      // per unit: where its observation's slots are
  // Residual actors (docs/training.md "Residual on the expert"): the policy
  // (sim::make_policy name) whose action vector ends every unit's observation,
  // obs_dim including it; empty for plain actors.
  std::string expert;
};
TeamSpec make_team_spec(const sim::Arena& arena, int team, const std::string& expert = "");
// What entity networks need of the team (rl/maddpg.h EntityTeam).
EntityTeam make_entity_team(const TeamSpec& spec);
// Floats of every unit's observation of `team`, end to end (the critic-only
// block of the other side, TrainConfig::critic_opponent_obs).
int team_obs_size(const sim::Arena& arena, int team);
// Writes team_obs_size(arena, team) floats: each unit's observation in slot order.
void observe_team(const sim::Arena& arena, int team, float* dst);

// The expert beside residual actors: once per step it acts for the whole team
// (it keeps its memory: tracks, frequency model, plan), and each unit's actor
// observation is the arena's followed by that unit's expert action vector in
// the team's frame (rl/env_adapter.h layout).
class ResidualExpert {
 public:
  explicit ResidualExpert(const TeamSpec& spec);
  void reset(const sim::Arena& arena, int team, uint64_t seed);
  // Runs the expert on the current state (once per step, before observe()).
  void step(const sim::Arena& arena, int team);
  // Unit u's actor observation: spec.agents[u].obs_dim floats.
  void observe(const sim::Arena& arena, int team, int u, float* dst) const;

 private:
  TeamSpec spec_;
  std::unique_ptr<sim::Policy> expert_;
  std::vector<sim::UavAction> actions_;
};

class ActorPolicy : public sim::Policy {
 public:
  // `nets` must outlive the policy; one unit per agent of `spec`.
  ActorPolicy(Maddpg& nets, TeamSpec spec, std::string name = "maddpg");
  const char* name() const override { return name_.c_str(); }
  void reset(const sim::Arena& arena, int team, uint64_t seed) override;
  void act(const sim::Arena& arena, int team, std::span<sim::UavAction> out) override;

 private:
  Maddpg& nets_;
  TeamSpec spec_;
  std::string name_;
  std::vector<float> obs_, act_;
  std::unique_ptr<ResidualExpert> expert_;  // residual actors only
};

}  // namespace skyisle::rl
