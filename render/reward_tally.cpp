// render/reward_tally.cpp — see reward_tally.h.
#include "render/reward_tally.h"

#include <algorithm>
#include <cmath>

#include "sim/scenario/geometry.h"

namespace skyisle::render {

RewardTally::RewardTally(const sim::Scenario& scenario) : params_(scenario.rewards) {
  // The same objective point and scale the arena gives the reward (sim/world/arena.cpp).
  const int obj = scenario.objective_index();
  inputs_.has_objective = obj >= 0;
  if (obj >= 0) inputs_.objective = sim::centroid(sim::island_outline(scenario.islands[size_t(obj)]));
  inputs_.diagonal = std::max(1.0, std::hypot(scenario.map_size.x, scenario.map_size.y));
}

void RewardTally::potential_of(std::span<const sim::UavState> uavs, int capture_holder, float capture_progress,
                               bool terminal, std::vector<float>& out) {
  out.assign(uavs.size(), 0.0f);
  if (terminal) return;
  state_.uavs.assign(uavs.begin(), uavs.end());
  state_.capture_holder = capture_holder;
  state_.capture_progress = capture_progress;
  inputs_.potential = std::span<float>(out);
  sim::reset_potential(params_, state_, inputs_, std::span<float>(out));  // 0 when shaping is off
}

void RewardTally::add(int step, std::span<const sim::UavState> uavs, int capture_holder, float capture_progress,
                      std::span<const float> rewards, bool terminal) {
  if (step == 0) {
    valid_ = true;
    recorded_[0] = recorded_[1] = unshaped_[0] = unshaped_[1] = 0;
    potential_of(uavs, capture_holder, capture_progress, terminal, phi_);
  } else if (valid_ && step == step_ + 1) {
    potential_of(uavs, capture_holder, capture_progress, terminal, next_);
    const float gamma = float(params_.shaping_gamma);
    for (size_t u = 0; u < rewards.size() && u < uavs.size(); ++u) {
      const int t = uavs[u].team & 1;
      const float before = u < phi_.size() ? phi_[u] : 0.0f;
      recorded_[t] += rewards[u];
      unshaped_[t] += rewards[u] - (gamma * next_[u] - before);
    }
    phi_.swap(next_);
  } else if (step != step_) {
    valid_ = false;
  }
  step_ = step;
}

}  // namespace skyisle::render
