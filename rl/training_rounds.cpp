// rl/training_rounds.cpp — see training_rounds.h.
#include "rl/training_rounds.h"

#include <algorithm>

#include "rl/maddpg_learner.h"
#include "rl/mappo_learner.h"
#include "rl/memory_plan.h"

namespace skyisle::rl {

namespace {

sim::RewardAllocation allocation_for(const TrainConfig& c, sim::RewardAllocation scenario_alloc) {
  switch (c.reward_allocation) {
    case AllocationChoice::Individual: return sim::RewardAllocation::Individual;
    case AllocationChoice::Team: return sim::RewardAllocation::Team;
    case AllocationChoice::Dynamic: return sim::RewardAllocation::Dynamic;
    case AllocationChoice::Auto:
      if (c.uses_bc()) return sim::RewardAllocation::Dynamic;  // rainbow: paper 2.1.3
      return scenario_alloc;
    case AllocationChoice::Scenario: return scenario_alloc;
  }
  return scenario_alloc;
}

}  // namespace

std::unique_ptr<Learner> make_red_learner(const TrainConfig& cfg, const sim::Arena& arena, WorkerPool* pool) {
  if (cfg.algo == Algorithm::Mappo) return std::make_unique<MappoLearner>(cfg, 0, 101, arena, pool);
  return std::make_unique<MaddpgLearner>(cfg, 0, cfg.variant, 101, arena, pool, residual_expert(cfg));
}

TrainingRounds::TrainingRounds(const sim::Scenario& s, TrainConfig& cfg) : scenario(s), seed(cfg.seed) {
  validate_config(cfg);
  scenario.max_steps = cfg.max_steps;
  scenario.rewards.allocation = allocation_for(cfg, s.rewards.allocation);
  apply_reward_overrides(cfg.reward_overrides, scenario.rewards);
  // Potential-based shaping is policy-invariant only with the learner's own
  // discount (Ng, Harada & Russell 1999): the run's gamma replaces the file's.
  scenario.rewards.shaping_gamma = cfg.gamma;
  // Claims for a stealable job of one task per env or per unit (rl/worker_pool.h
  // run_tasks: the rollout's per-env tasks, MAPPO's per-agent tasks).
  sim::WorkerPoolOptions po;
  po.steal_capacity = std::max(cfg.envs, s.red.size + s.blue.size);
  pool = std::make_unique<WorkerPool>(cfg.threads, po);
  // Below 8 envs a pool hand-off per step costs more than it saves: the envs
  // step on the caller's thread and the pool serves the updates.
  envs = std::make_unique<sim::VecEnv>(scenario, cfg.envs, cfg.seed, *pool,
                                       sim::VecEnvOptions{sim::Episodes::ByCaller, cfg.envs >= 8 ? 0 : 1});
  const sim::Arena& arena = envs->arena(0);
  resolve_buffer_size(cfg, arena, residual_expert(cfg));
  memory_line = check_memory(cfg, arena, residual_expert(cfg));
  red = make_red_learner(cfg, arena, pool.get());
  blue = make_blue_side(cfg, *red, arena, pool.get());
  learners.push_back(red.get());
  if (blue.learner) learners.push_back(blue.learner.get());
  rollout = std::make_unique<Rollout>(*envs, RolloutTasks{pool.get(), cfg.envs >= 8});
}

void TrainingRounds::play_round(int R, int episodes, RunCounters& counters) {
  const double progress = double(counters.episodes_done) / double(episodes);
  if (blue.opponent) blue.opponent->begin_round(counters.episodes_done);
  for (Learner* l : learners) l->begin_round(progress);
  rollout->run_round(R, counters.episodes_done, seed, learners, blue.opponent.get(), counters);
}

}  // namespace skyisle::rl
