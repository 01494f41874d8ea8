// rl/nstep.cpp — n-step returns cut at terminals, bootstrapping on truncation.
#include "rl/nstep.h"

#include <stdexcept>

namespace skyisle::rl {

NStepResult nstep_returns(std::span<const NStepStep> window, int n, int num_agents, float gamma,
                          float* returns, float* team_return) {
  if (n < 1) throw std::invalid_argument("nstep_returns: n must be >= 1");
  if (window.empty()) throw std::invalid_argument("nstep_returns: empty window");
  if (returns)
    for (int a = 0; a < num_agents; ++a) returns[a] = 0.0f;
  double team = 0.0;
  double disc = 1.0;  // gamma^k
  NStepResult r;
  const int limit = n < int(window.size()) ? n : int(window.size());
  for (int k = 0; k < limit; ++k) {
    const NStepStep& s = window[k];
    double mean = 0.0;
    for (int a = 0; a < num_agents; ++a) {
      const float rw = s.rewards[a];
      if (returns) returns[a] += float(disc) * rw;
      mean += rw;
    }
    if (num_agents > 0) team += disc * (mean / num_agents);
    disc *= gamma;
    r.steps = k + 1;
    if (s.terminated) {  // terminal state: its value is 0, no bootstrap
      r.bootstrap = false;
      r.discount = 0.0f;
      if (team_return) *team_return = float(team);
      return r;
    }
    if (s.truncated) break;  // time limit: bootstrap from the final observation
  }
  if (r.steps < n && !window[r.steps - 1].truncated)
    throw std::invalid_argument("nstep_returns: window shorter than n without an episode end");
  r.bootstrap = true;
  r.discount = float(disc);
  if (team_return) *team_return = float(team);
  return r;
}

}  // namespace skyisle::rl
