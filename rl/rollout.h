// rl/rollout.h — one round of episodes over the VecEnv (rl/trainer.h "Rounds",
// paper Algorithm 1's inner loop): env k starts episode first + k with its own
// seed; then, while any env is in flight, every side observes, the learners and
// network opponents act batched over the active envs, scripted opponents act per
// env, the envs step, finished envs give their final observations, the learners
// take the step's transitions, and learners whose cadence is due update. The
// round ends when every env has ended (finished envs wait), so a checkpoint
// after it has no episode in flight.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "rl/learner.h"
#include "rl/network_side.h"
#include "rl/opponents.h"
#include "rl/run_state.h"
#include "sim/world/action.h"
#include "sim/world/types.h"
#include "sim/world/vec_env.h"

namespace skyisle::rl {

class Rollout {
 public:
  Rollout(sim::VecEnv& envs, RolloutTasks tasks);

  // learners: red first, then a learning blue; blue: the opponent when blue does
  // not learn (else null). Counts env steps and update cadence into counters.
  void run_round(int rounds_envs, int first_episode, uint64_t seed, std::span<Learner* const> learners,
                 Opponent* blue, RunCounters& counters);
  // Red's metrics of env k's episode of the last round.
  const sim::EpisodeMetrics& metrics(int env) const { return metrics_[size_t(env)]; }

 private:
  // Update rounds every update_every() env steps of the first learner (the
  // learners of a run share it: counters.steps_since_update is the checkpoint's).
  static void update_when_due(std::span<Learner* const> learners, RunCounters& counters);

  sim::VecEnv& envs_;
  RolloutTasks tasks_;
  std::vector<sim::UavAction> actions_;  // [E][num_uavs]
  std::vector<uint8_t> active_;
  std::vector<int> active_list_;
  std::vector<sim::EpisodeMetrics> metrics_;
};

}  // namespace skyisle::rl
