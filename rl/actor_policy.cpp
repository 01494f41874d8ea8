// rl/actor_policy.cpp — see actor_policy.h.
#include "rl/actor_policy.h"

#include <algorithm>
#include <stdexcept>

#include "sim/policy/policy.h"
#include "sim/world/side_frame.h"

namespace skyisle::rl {

int team_obs_size(const sim::Arena& arena, int team) {
  int n = 0;
  for (int u = 0; u < arena.team_size(team); ++u) n += arena.obs_size(team, u);
  return n;
}

void observe_team(const sim::Arena& arena, int team, float* dst) {
  for (int u = 0; u < arena.team_size(team); ++u) {
    arena.observe(team, u, dst);
    dst += arena.obs_size(team, u);
  }
}

TeamSpec make_team_spec(const sim::Arena& arena, int team, const std::string& expert) {
  TeamSpec s;
  s.team = team;
  s.expert = expert;
  s.action_layout = arena.action_layout(team);
  for (int u = 0; u < arena.team_size(team); ++u) {
    sim::UavType type = arena.state().uav(team, u).type;
    HeadLayout h = make_head_layout(s.action_layout, type);
    AgentSpec a;
    a.continuous = h.continuous;
    for (int d = 0; d < h.num_discrete; ++d) a.discrete_heads.push_back(h.discrete[size_t(d)].size);
    a.obs_dim = arena.obs_size(team, u) + (expert.empty() ? 0 : a.action_dim());
    s.types.push_back(type);
    s.heads.push_back(h);
    s.agents.push_back(a);
    const sim::ObservationLayout& L = arena.obs_layout(team, type);
    s.slots.push_back({L.own, L.own_size, L.friends, L.friend_stride, L.friend_count, L.enemies, L.enemy_stride,
                       L.enemy_count, L.objective, L.objective_size, L.size});
  }
  return s;
}

EntityTeam make_entity_team(const TeamSpec& spec) {
  EntityTeam t;
  for (size_t u = 0; u < spec.agents.size(); ++u)
    t.units.push_back({spec.types[u] == sim::UavType::Recon, spec.slots.at(u), spec.heads[u]});
  t.radar_choices = spec.action_layout.radar_choices;
  t.jammer_choices = spec.action_layout.jammer_choices;
  return t;
}

ResidualExpert::ResidualExpert(const TeamSpec& spec) : spec_(spec), expert_(sim::make_policy(spec.expert)) {
  if (!expert_) throw std::invalid_argument("residual actors: unknown expert policy '" + spec.expert + "'");
  actions_.assign(spec_.agents.size(), sim::UavAction{});
}

void ResidualExpert::reset(const sim::Arena& arena, int team, uint64_t seed) { expert_->reset(arena, team, seed); }

void ResidualExpert::step(const sim::Arena& arena, int team) {
  std::fill(actions_.begin(), actions_.end(), sim::UavAction{});
  expert_->act(arena, team, actions_);
}

void ResidualExpert::observe(const sim::Arena& arena, int team, int u, float* dst) const {
  arena.observe(team, u, dst);
  const HeadLayout& h = spec_.heads[size_t(u)];
  // The mirror of the side frame is its own inverse: world -> team frame.
  from_uav_action(h, sim::to_world_action(actions_[size_t(u)], team), dst + arena.obs_size(team, u));
}

ActorPolicy::ActorPolicy(Maddpg& nets, TeamSpec spec, std::string name)
    : nets_(nets), spec_(std::move(spec)), name_(std::move(name)) {
  if (int(spec_.agents.size()) != nets_.num_agents())
    throw std::invalid_argument("ActorPolicy: team spec and networks disagree on the number of units");
  int mo = 0, ma = 0;
  for (const auto& a : spec_.agents) {
    mo = std::max(mo, a.obs_dim);
    ma = std::max(ma, a.action_dim());
  }
  obs_.assign(size_t(mo), 0.0f);
  act_.assign(size_t(ma), 0.0f);
  if (!spec_.expert.empty()) expert_ = std::make_unique<ResidualExpert>(spec_);
}

void ActorPolicy::reset(const sim::Arena& arena, int team, uint64_t seed) {
  if (expert_) expert_->reset(arena, team, seed);
}

void ActorPolicy::act(const sim::Arena& arena, int team, std::span<sim::UavAction> out) {
  if (expert_) expert_->step(arena, team);
  for (int u = 0; u < arena.team_size(team) && u < nets_.num_agents(); ++u) {
    if (expert_)
      expert_->observe(arena, team, u, obs_.data());
    else
      arena.observe(team, u, obs_.data());
    const float* raw = nets_.actor_forward(u, obs_.data(), 1);
    deterministic_action(spec_.heads[size_t(u)], raw, act_.data());
    // The actor acts in its team's frame (sim/world/side_frame.h); the world gets it back.
    out[size_t(u)] = sim::to_world_action(to_uav_action(spec_.heads[size_t(u)], act_.data()), team);
  }
}

}  // namespace skyisle::rl
