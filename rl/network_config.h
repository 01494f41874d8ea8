// rl/network_config.h — the one mapping from a run's TrainConfig to the
// MaddpgConfig of its networks. The trainer builds its learners with it and
// rl/checkpoint.cpp rebuilds a checkpoint's networks from the stored config with
// it, so a key added to both (docs/training.md) is wired in one place.
#pragma once
#include "rl/maddpg.h"
#include "rl/train_config.h"

namespace skyisle::rl {

// critic_obs: the critic-only floats of every row (critic_opponent_obs), 0 when off.
// residual_actors: the team flies residual actors (TeamSpec::expert set), which
// take config residual_logit; plain actors keep 0. The seed is left at its
// default: each caller salts its own (rl/maddpg_learner.cpp).
MaddpgConfig maddpg_config(const TrainConfig& c, int max_batch, int critic_obs, bool residual_actors);

}  // namespace skyisle::rl
