// rl/training_rounds.h — the rounds of a training run (rl/trainer.h "Rounds")
// without its run folder: the run's scenario (max_steps, reward allocation and
// shaping gamma from the config), the worker pool, the VecEnv, red's learner and
// the blue side, and the Rollout that plays a round over them. rl/trainer.cpp
// drives them with checkpoints, metrics and validation around each round;
// `skyisle bench train` (app/cmd_bench_train.cpp) times the same rounds, so
// the benchmark measures the code path `train` runs.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "rl/learner.h"
#include "rl/opponents.h"
#include "rl/rollout.h"
#include "rl/run_state.h"
#include "rl/train_config.h"
#include "rl/worker_pool.h"
#include "sim/scenario/scenario.h"
#include "sim/world/vec_env.h"

namespace skyisle::rl {

// The learner of the config's algorithm and variant (rl/learner.h): every variant
// of the paper is Rainbow-MADDPG with some parts on; a new algorithm is one more
// branch here.
std::unique_ptr<Learner> make_red_learner(const TrainConfig& cfg, const sim::Arena& arena, WorkerPool* pool);

struct TrainingRounds {
  // Validates cfg and resolves its buffer_size = 0 in place; checks the memory
  // the run needs (ConfigError, rl/memory_plan.h) before anything big.
  TrainingRounds(const sim::Scenario& s, TrainConfig& cfg);

  // Episodes [counters.episodes_done, + R) in envs 0..R-1; counts their steps.
  // The learners' exploration progress is episodes_done / episodes.
  void play_round(int R, int episodes, RunCounters& counters);

  sim::Scenario scenario;  // the run's (max_steps, rewards resolved)
  uint64_t seed = 0;       // the run's: episode k's seed derives from it
  std::string memory_line;  // check_memory()'s estimate, printed when the run starts
  std::unique_ptr<WorkerPool> pool;
  // The rollout envs: a round starts episode episodes_done + k in env k with
  // its own seed and runs until all of them ended.
  std::unique_ptr<sim::VecEnv> envs;
  std::unique_ptr<Learner> red;
  BlueSide blue;
  std::vector<Learner*> learners;  // red, then a learning blue: the checkpoint's order
  std::unique_ptr<Rollout> rollout;
};

}  // namespace skyisle::rl
