// rl/gae.h — generalized advantage estimation (Schulman et al. 2016, "High-
// Dimensional Continuous Control Using Generalized Advantage Estimation", eq. 16)
// and the value targets of MAPPO (Yu et al. 2022, section 3: GAE with a
// centralized value function), over the learner's rollout storage.
//
// Shape legend: T = storage steps (rows), C = streams (columns: env x agent).
// Storage is step-major, [T][C]: stream c's step t at t * C + c. Stream c holds
// one episode segment of len[c] steps (rows t >= len[c] are not read or written).
// How the segment ended decides its bootstrap:
//   Terminated  the episode ended in a terminal state: V(s_T) = 0;
//   Truncated   the step limit cut it (or the segment stops mid-episode): the
//               value of the final observation, last_value[c], stands for the
//               rest (Pardo et al. 2018, "Time Limits in Reinforcement Learning").
//   delta_t = r_t + gamma * V_{t+1} - V_t        V_{len} = bootstrap above
//   A_t     = delta_t + gamma * lambda * A_{t+1} A_{len} = 0
//   R_t     = A_t + V_t                          (the value target, the TD(lambda) return)
// Double accumulation; no allocation.
#pragma once
#include <cstdint>

namespace skyisle::rl {

enum class SegmentEnd : uint8_t { Terminated = 0, Truncated = 1 };

struct GaeInput {
  int T = 0, C = 0;
  const float* reward = nullptr;      // [T][C]
  const float* value = nullptr;       // [T][C] V(s_t), de-normalised
  const float* last_value = nullptr;  // [C] V of the observation after the segment's last step
  const int* len = nullptr;           // [C] steps of each stream, 0..T
  const SegmentEnd* end = nullptr;    // [C]
  double gamma = 0.99, lambda = 0.95;
};

// Writes advantages and value targets [T][C] for the rows t < len[c].
void compute_gae(const GaeInput& in, float* advantage, float* target);

}  // namespace skyisle::rl
