// rl/network_side.cpp — see network_side.h.
#include "rl/network_side.h"

#include <algorithm>

#include "rl/gumbel_softmax.h"
#include "sim/world/side_frame.h"

namespace skyisle::rl {

void NetworkSide::init(int team, TeamSpec spec, Maddpg* nets, int opponent_obs, int E, const sim::Arena& arena) {
  team_ = team;
  spec_ = std::move(spec);
  nets_ = nets;
  opponent_obs_ = opponent_obs;
  team_base_ = team == 0 ? 0 : arena.team_size(0);
  uavs_ = arena.num_uavs();
  experts_.clear();
  if (!spec_.expert.empty())
    for (int k = 0; k < E; ++k) experts_.push_back(std::make_unique<ResidualExpert>(spec_));
  total_obs_ = total_act_ = 0;
  obs_off_.clear();
  act_off_.clear();
  for (const auto& a : spec_.agents) {
    obs_off_.push_back(total_obs_);
    act_off_.push_back(total_act_);
    total_obs_ += a.obs_dim;
    total_act_ += a.action_dim();
  }
  total_obs_ += opponent_obs_;
  obs_.assign(size_t(E) * total_obs_, 0.0f);
  act_.assign(size_t(E) * total_act_, 0.0f);
  final_obs_.assign(size_t(E) * total_obs_, 0.0f);
  // One gather buffer per network group: the rows of all its agents, at most a batch.
  const auto& groups = nets_->network_groups();
  gather_.resize(groups.size());
  for (size_t k = 0; k < groups.size(); ++k) {
    const size_t rows = std::min(groups[k].size() * size_t(E), size_t(nets_->config().max_batch));
    gather_[k].assign(rows * size_t(spec_.agents[size_t(groups[k].front())].obs_dim), 0.0f);
  }
}

void NetworkSide::begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed) {
  if (!experts_.empty()) experts_[size_t(env)]->reset(arena, team_, sim::mix_seed(episode_seed, 11 + uint64_t(team_)));
}

void NetworkSide::observe(int env, const sim::Arena& a, bool final) {
  float* dst = final ? final_obs_row(env) : obs_row(env);
  if (!experts_.empty()) {
    // Residual actors: the expert acts on this state once; its actions end the observations.
    ResidualExpert& e = *experts_[size_t(env)];
    e.step(a, team_);
    for (size_t u = 0; u < spec_.agents.size(); ++u) e.observe(a, team_, int(u), dst + obs_off_[u]);
  } else {
    for (size_t u = 0; u < spec_.agents.size(); ++u) a.observe(team_, int(u), dst + obs_off_[u]);
  }
  // The critic-only block: every opponent unit's own observation (its frame).
  if (opponent_obs_ > 0) observe_team(a, 1 - team_, dst + (total_obs_ - opponent_obs_));
}

void NetworkSide::act(std::span<const int> active, const RolloutTasks& tasks, const Exploration* explore,
                      std::span<sim::UavAction> actions) {
  const int n = int(active.size());
  // Agent i's raw outputs `x` for active env row j -> its command in `actions`.
  auto emit = [&](int i, int j, const float* x) {
    const HeadLayout& h = spec_.heads[size_t(i)];
    const int k = active[size_t(j)];
    float* av = act_row(k) + act_off_[size_t(i)];
    if (explore) {
      sim::Rng& rng = (*explore->rngs)[size_t(i)];
      exploratory_action(h, x, explore->sigma, explore->temperature, explore->random_share, rng, av);
      // explore_discrete < 1: this unit-step keeps the noisy commands but flies
      // the actor's argmax heads (the evaluated policy) instead of the samples.
      if (explore->discrete_share < 1.0 && rng.uniform() >= explore->discrete_share) {
        for (int d = 0; d < h.num_discrete; ++d) {
          const HeadBlock& b = h.discrete[size_t(d)];
          std::fill(av + b.offset, av + b.offset + b.size, 0.0f);
          av[b.offset + argmax(x + b.offset, b.size)] = 1.0f;
        }
      }
    } else
      deterministic_action(h, x, av);
    // Nets see their side in the team-relative frame; blue's command is mirrored back.
    actions[size_t(k) * uavs_ + size_t(team_base_ + i)] = sim::to_world_action(to_uav_action(h, av), team_);
  };
  auto obs_row_of = [&](int i, int j) { return obs_row(active[size_t(j)]) + obs_off_[size_t(i)]; };
  const auto& groups = nets_->network_groups();
  const int max_b = nets_->config().max_batch;
  tasks.run(int(groups.size()), [&](int k) {
    const std::vector<int>& g = groups[size_t(k)];
    const int rep = g.front();
    const int O = spec_.agents[size_t(rep)].obs_dim, A = spec_.agents[size_t(rep)].action_dim();
    float* buf = gather_[size_t(k)].data();
    const int rows = int(g.size()) * n;  // row r: agent g[r / n] in active env r % n
    for (int r0 = 0; r0 < rows; r0 += max_b) {
      const int b = std::min(max_b, rows - r0);
      for (int r = 0; r < b; ++r) std::copy_n(obs_row_of(g[size_t((r0 + r) / n)], (r0 + r) % n), O, buf + size_t(r) * O);
      const float* raw = nets_->actor_forward(rep, buf, b);
      for (int r = 0; r < b; ++r) emit(g[size_t((r0 + r) / n)], (r0 + r) % n, raw + size_t(r) * A);
    }
  });
}

}  // namespace skyisle::rl
