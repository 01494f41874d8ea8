// render/reward_tally.cpp — see reward_tally.h.
#include "render/reward_tally.h"

#include <algorithm>
#include <cmath>

#include "sim/geometry.h"

namespace skyisle::render {

RewardTally::RewardTally(const sim::Scenario& scenario) : params_(scenario.rewards) {
  // The same objective point and scale the arena gives the reward (sim/arena.cpp).
  const int obj = scenario.objective_index();
  inputs_.has_objective = obj >= 0;
  if (obj >= 0) inputs_.objective = sim::centroid(sim::island_outline(scenario.islands[size_t(obj)]));
  inputs_.diagonal = std::max(1.0, std::hypot(scenario.map_size.x, scenario.map_size.y));
}

void RewardTally::potential_of(const FrameView& f, bool terminal, std::vector<float>& out) {
  out.assign(f.uavs.size(), 0.0f);
  if (terminal) return;
  state_.uavs.assign(f.uavs.begin(), f.uavs.end());
  state_.capture_holder = f.capture_holder;
  state_.capture_progress = f.capture_progress;
  inputs_.potential = std::span<float>(out);
  sim::reset_potential(params_, state_, inputs_, std::span<float>(out));  // 0 when shaping is off
}

void RewardTally::add(const FrameView& f, std::span<const float> rewards, bool terminal) {
  if (first_ || f.step == 0) {
    first_ = false;
    recorded_[0] = recorded_[1] = unshaped_[0] = unshaped_[1] = 0;
    potential_of(f, terminal, phi_);
  } else {
    potential_of(f, terminal, next_);
    const float gamma = float(params_.shaping_gamma);
    for (size_t u = 0; u < rewards.size() && u < f.uavs.size(); ++u) {
      const int t = f.uavs[u].team & 1;
      const float before = u < phi_.size() ? phi_[u] : 0.0f;
      recorded_[t] += rewards[u];
      unshaped_[t] += rewards[u] - (gamma * next_[u] - before);
    }
    phi_.swap(next_);
  }
}

void RewardTally::fill(FrameView& f) const {
  for (int t = 0; t < 2; ++t) {
    f.score[t] = recorded_[t];
    f.unshaped[t] = unshaped_[t];
  }
  f.has_unshaped = true;
}

}  // namespace skyisle::render
