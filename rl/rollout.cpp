// rl/rollout.cpp — see rollout.h.
#include "rl/rollout.h"

#include "sim/world/arena.h"

namespace skyisle::rl {

Rollout::Rollout(sim::VecEnv& envs, RolloutTasks tasks) : envs_(envs), tasks_(tasks) {
  const int E = envs.num_envs();
  actions_.assign(size_t(E) * envs.arena(0).num_uavs(), sim::UavAction{});
  active_.assign(size_t(E), 0);
  active_list_.reserve(size_t(E));
  metrics_.resize(size_t(E));
}

void Rollout::update_when_due(std::span<Learner* const> learners, RunCounters& c) {
  const int64_t every = learners.front()->update_every();
  if (every <= 0) return;
  while (c.steps_since_update >= every) {
    c.steps_since_update -= every;
    for (Learner* l : learners) l->update();
  }
}

void Rollout::run_round(int R, int first_episode, uint64_t seed, std::span<Learner* const> learners, Opponent* blue,
                        RunCounters& counters) {
  const int U = envs_.arena(0).num_uavs();
  const int NR = envs_.arena(0).team_size(0);
  for (int k = 0; k < R; ++k) {
    const uint64_t episode_seed = sim::mix_seed(seed ^ 0x5eedULL, uint64_t(first_episode + k));
    envs_.start(k, episode_seed);
    const sim::Arena& a = envs_.arena(k);
    if (blue) blue->begin_episode(k, a, episode_seed, first_episode + k);
    for (Learner* l : learners) l->begin_episode(k, a, episode_seed);
    active_[size_t(k)] = 1;
  }
  for (;;) {
    active_list_.clear();
    for (int k = 0; k < R; ++k)
      if (active_[size_t(k)]) active_list_.push_back(k);
    if (active_list_.empty()) break;
    const int n = int(active_list_.size());
    tasks_.run(n, [&](int j) {
      const int k = active_list_[size_t(j)];
      for (Learner* l : learners) l->observe(k, envs_.arena(k), false);
      if (blue) blue->observe(k, envs_.arena(k), false);
    });
    for (Learner* l : learners) l->act(active_list_, tasks_, actions_);
    if (blue) blue->act(active_list_, tasks_, actions_);
    // Per env, one task from the scripted commands to the final observations:
    // every part reads and writes env k only, so one hand-off serves them all.
    tasks_.run(n, [&](int j) {
      const int k = active_list_[size_t(j)];
      std::span<sim::UavAction> all(actions_.data() + size_t(k) * U, size_t(U));
      if (blue) blue->act_env(k, envs_.arena(k), all.subspan(size_t(NR)));
      for (Learner* l : learners) l->before_step(k, envs_.arena(k));
      envs_.step_env(k, all);
      if (envs_.arena(k).state().done()) {
        for (Learner* l : learners) l->observe(k, envs_.arena(k), true);
        if (blue) blue->observe(k, envs_.arena(k), true);
      }
    });
    for (int k : active_list_) {
      const sim::Arena& a = envs_.arena(k);
      for (Learner* l : learners) l->add_transition(k, a);
      ++counters.env_steps;
      ++counters.steps_since_update;
      if (a.state().done()) {
        active_[size_t(k)] = 0;
        metrics_[size_t(k)] = a.metrics(0);
        for (Learner* l : learners) l->end_episode(k, a);
      }
    }
    update_when_due(learners, counters);
  }
  for (Learner* l : learners) l->end_round();
}

}  // namespace skyisle::rl
