// rl/nstep.h — n-step returns (paper 2.2 (2), Rainbow: Hessel et al. 2018; n = 3,
// paper Table 2 / section 4). Pure functions; the prioritized replay calls them on
// the fly at sample time from the stored per-step rewards, so nothing is
// precomputed and n, gamma can change without refilling the buffer.
//
// For a window starting at timestep i of one env stream, with steps k = 0..n-1:
//   m = first k+1 such that step i+k terminated or was truncated, else n;
//   R_a   = sum_{k<m} gamma^k r_{i+k, a}                (local return per agent, for
//                                                         each agent's own critic)
//   R_team= sum_{k<m} gamma^k mean_a r_{i+k, a}         (team return, team critic)
//   bootstrap: false if step i+m-1 terminated (a terminal state has value 0);
//              true otherwise (window full, or truncation: a time limit is not a
//              terminal, so bootstrap from the episode's final observation);
//   discount = bootstrap ? gamma^m : 0, so the target is R + discount * Q'(s_{i+m}).
#pragma once
#include <span>

namespace skyisle::rl {

// One step of a window: pointer to that step's per-agent rewards [num_agents].
struct NStepStep {
  const float* rewards = nullptr;
  bool terminated = false;   // the env reached a terminal state after this step
  bool truncated = false;    // the episode was cut by the time limit after this step
};

struct NStepResult {
  int steps = 0;             // m (1..n)
  bool bootstrap = false;
  float discount = 0.0f;     // gamma^m if bootstrap else 0
};

// window: the steps i, i+1, ... that exist (window.size() >= 1; only the first
// n are read; if fewer than n are given and none ends the episode, the caller's
// window is incomplete -> throws std::invalid_argument). Writes returns[num_agents]
// (may be nullptr) and *team_return (may be nullptr).
NStepResult nstep_returns(std::span<const NStepStep> window, int n, int num_agents, float gamma,
                          float* returns, float* team_return);

}  // namespace skyisle::rl
