// render/reward_tally.h — each side's reward so far without the
// potential-based shaping, for the HUD. A recording (and a live world) holds
// the rewards the learner received (sim/world/rewards.h: with profile `mission` they
// include F_i = shaping_gamma * Phi_i(s') - Phi_i(s)); Phi_i depends only on
// what a frame records (positions, alive, capture holder and progress), so the
// shaping of every step can be recomputed and taken out, leaving the reward
// table's part (kills, detections, losses, capture, win/loss, survival).
#pragma once
#include <span>
#include <vector>

#include "sim/world/rewards.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::render {

class RewardTally {
 public:
  explicit RewardTally(const sim::Scenario& scenario);

  // One state after another from step 0 (which restarts the sums); a state that
  // does not follow the last one (a seek, a first state past 0) stops the
  // tally until the next step 0. `rewards`: per unit, received arriving at this
  // state; `terminal`: the battle ended here by elimination or capture (Phi is
  // 0 in a terminal state), not by the time limit.
  void add(int step, std::span<const sim::UavState> uavs, int capture_holder, float capture_progress,
           std::span<const float> rewards, bool terminal);

  // The sums are those of the state at `step`, followed from step 0.
  bool covers(int step) const { return valid_ && step == step_; }
  double recorded(int team) const { return recorded_[team & 1]; }
  double unshaped(int team) const { return unshaped_[team & 1]; }

 private:
  void potential_of(std::span<const sim::UavState> uavs, int capture_holder, float capture_progress,
                    bool terminal, std::vector<float>& out);

  sim::RewardParams params_;
  sim::RewardInputs inputs_;
  bool valid_ = false;
  int step_ = -1;
  double recorded_[2] = {0, 0}, unshaped_[2] = {0, 0};
  sim::WorldState state_;          // the fields Phi reads, copied from the state
  std::vector<float> phi_, next_;  // Phi per unit of the previous / this state
};

}  // namespace skyisle::render
