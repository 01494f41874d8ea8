// rl/network_side.h — a team flown by actor networks during rollouts: its rows
// of observations, flown action vectors and final observations per env, the
// residual experts beside its actors, and batched actor inference over the
// active envs. The learners (rl/maddpg_learner.h) and the network opponents
// (rl/opponents.h: self-play, a frozen checkpoint) fly their team through it;
// what a side learns from the rows is the learner's business.
//
// Row layout ([E][...], env-major): each unit's observation at obs_off[u] (the
// team picture of paper 2.1.1, in the side-symmetric frame of sim/world/side_frame.h),
// then the critic-only block of the opponents' own observations
// (critic_opponent_obs, docs/training.md "Critics that see the opponents").
#pragma once
#include <memory>
#include <span>
#include <vector>

#include "rl/actor_policy.h"
#include "rl/env_adapter.h"
#include "rl/maddpg.h"
#include "rl/worker_pool.h"
#include "sim/world/action.h"
#include "sim/world/arena.h"
#include "sim/world/random.h"

namespace skyisle::rl {

// Rollout loops: a pool hand-off costs a thread wake-up per call (tens of µs,
// milliseconds on a loaded machine) while one env step or a batch-of-E actor
// pass costs a few µs, so rollouts run on the caller's thread unless there are
// many envs (parallel = envs >= 8); the pool is kept for the updates (batch 256),
// where it pays.
struct RolloutTasks {
  WorkerPool* pool = nullptr;
  bool parallel = false;
  template <typename F>
  void run(int n, F&& f) const {
    if (parallel) {
      run_tasks(pool, n, f);
    } else {
      for (int t = 0; t < n; ++t) f(t);
    }
  }
};

// Exploration of one round's unit-steps (rl/env_adapter.h exploratory_action);
// rngs holds one generator per agent.
struct Exploration {
  float sigma = 0, temperature = 1, random_share = 0;
  double discrete_share = 1;  // explore_discrete: share of unit-steps flying sampled heads
  std::vector<sim::Rng>* rngs = nullptr;
};

class NetworkSide {
 public:
  // nets must outlive the side; arena is any arena of the run (sizes only).
  void init(int team, TeamSpec spec, Maddpg* nets, int opponent_obs, int envs, const sim::Arena& arena);

  int team() const { return team_; }
  const TeamSpec& spec() const { return spec_; }
  Maddpg& nets() const { return *nets_; }
  int total_obs() const { return total_obs_; }
  int total_act() const { return total_act_; }
  int opponent_obs() const { return opponent_obs_; }
  const std::vector<int>& obs_offsets() const { return obs_off_; }
  const std::vector<int>& act_offsets() const { return act_off_; }
  float* obs_row(int env) { return obs_.data() + size_t(env) * total_obs_; }
  float* act_row(int env) { return act_.data() + size_t(env) * total_act_; }
  float* final_obs_row(int env) { return final_obs_.data() + size_t(env) * total_obs_; }
  const float* obs_row(int env) const { return obs_.data() + size_t(env) * total_obs_; }
  const float* act_row(int env) const { return act_.data() + size_t(env) * total_act_; }

  // A new episode in env k: the residual experts restart from its seed.
  void begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed);
  // This team's observations of env k into its row (final: the final-observation row).
  void observe(int env, const sim::Arena& arena, bool final);
  // Batched actor inference over the active envs, one task per network group: an
  // agent alone (paper networks), or a unit type (entity networks: its agents share
  // one actor, so 50 passes of batch E become one of batch 50 E). explore = nullptr:
  // the deterministic policy. Writes the action rows and this team's commands in
  // `actions` ([E][num_uavs], world frame).
  void act(std::span<const int> active, const RolloutTasks& tasks, const Exploration* explore,
           std::span<sim::UavAction> actions);

 private:
  int team_ = 0, team_base_ = 0, uavs_ = 0;
  TeamSpec spec_;
  Maddpg* nets_ = nullptr;
  std::vector<float> obs_, act_, final_obs_;
  std::vector<std::vector<float>> gather_;  // per network group: its agents' rows, agent-major
  int total_obs_ = 0, total_act_ = 0, opponent_obs_ = 0;
  std::vector<int> obs_off_, act_off_;
  // Residual actors (spec.expert set): the expert beside them, one per env.
  std::vector<std::unique_ptr<ResidualExpert>> experts_;
};

}  // namespace skyisle::rl
