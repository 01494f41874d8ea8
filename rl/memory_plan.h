// rl/memory_plan.h — how much memory a training run will hold, decided before
// anything big is allocated: the replay slots (rl/prioritized_replay.h layout),
// the networks with their targets, gradients and Adam moments, the update
// workspaces, and the demonstrations and self-imitation ring of the warm start.
// A run that would not fit is refused with a message naming the keys to lower
// (README "Memory"); buffer_size = 0 is resolved here to the paper's 5e5 slots
// (Table 2) or as many as fit in 2 GiB.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "rl/actor_policy.h"
#include "rl/train_config.h"
#include "sim/world/arena.h"

namespace skyisle::rl {

// Replay slots that buffer_size = 0 stands for with these learning agents: the
// paper's 5e5 (Table 2), or as many as fit in 2 GiB when the slots are larger.
int64_t auto_buffer_slots(const std::vector<AgentSpec>& agents, bool per, double critic_obs = 0);

// Rough resident size of one learning side, in bytes.
struct MemoryEstimate {
  double buffer = 0, nets = 0, batch = 0;
  double total() const { return buffer + nets + batch; }
};

// critic_obs: the critic-only block of every row (critic_opponent_obs), 0 when off.
MemoryEstimate estimate_side(const TeamSpec& spec, const TrainConfig& c, bool per, double critic_obs = 0);

// MemAvailable of /proc/meminfo, else the physical memory, else 0 (unknown).
double available_memory_bytes();

// buffer_size = 0: the automatic size for red's team of `arena` (with a learning
// blue side each side's buffer is sized so). red_expert: red's residual expert, "" for none.
void resolve_buffer_size(TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert);

// The whole run's estimate against the limit (max_memory_gb, else 80 % of the
// available memory). Returns the "memory: ..." line printed when the run starts;
// throws ConfigError when the run would not fit.
std::string check_memory(const TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert);

}  // namespace skyisle::rl
