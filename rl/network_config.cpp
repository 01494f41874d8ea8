// rl/network_config.cpp — see network_config.h.
#include "rl/network_config.h"

namespace skyisle::rl {

MaddpgConfig maddpg_config(const TrainConfig& c, int max_batch, int critic_obs, bool residual_actors) {
  MaddpgConfig mc;
  mc.critic_obs = critic_obs;
  mc.hidden = c.hidden;
  mc.actor_lr = float(c.actor_lr);
  mc.critic_lr = float(c.critic_lr);
  mc.tau = float(c.tau);
  mc.grad_clip = float(c.grad_clip);
  mc.logit_reg = float(c.logit_reg);
  mc.temperature = float(c.gumbel_temperature);
  mc.max_batch = max_batch;
  mc.priority = c.priority_mode;
  if (residual_actors) mc.residual_logit = float(c.residual_logit);
  mc.arch = c.arch;
  mc.entity_width = c.entity_width;
  mc.update_agents = c.update_agents;
  return mc;
}

}  // namespace skyisle::rl
