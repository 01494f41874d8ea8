// render/reward_tally.h — each side's reward so far, as recorded and without
// the potential-based shaping, for the HUD. A recording stores the rewards the
// learner received (sim/rewards.h: with profile `mission` they include
// F_i = shaping_gamma * Phi_i(s') - Phi_i(s)); Phi_i depends only on what a
// frame records (positions, alive, capture holder and progress), so the
// shaping of every step can be recomputed and taken out, leaving the reward
// table's part (kills, detections, losses, capture, win/loss, survival).
#pragma once
#include <span>
#include <vector>

#include "render/scene.h"
#include "sim/rewards.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace skyisle::render {

class RewardTally {
 public:
  explicit RewardTally(const sim::Scenario& scenario);

  // Frames in order from the first (step 0, which resets the sums). `rewards`:
  // per unit, received arriving at this frame; `terminal`: the battle ended
  // here by elimination or capture (Phi is 0 in a terminal state), not by the
  // time limit.
  void add(const FrameView& frame, std::span<const float> rewards, bool terminal);
  // Copies the sums into the view (score = as recorded; unshaped = without shaping).
  void fill(FrameView& frame) const;

  double recorded(int team) const { return recorded_[team & 1]; }
  double unshaped(int team) const { return unshaped_[team & 1]; }

 private:
  void potential_of(const FrameView& frame, bool terminal, std::vector<float>& out);

  sim::RewardParams params_;
  sim::RewardInputs inputs_;
  bool first_ = true;
  double recorded_[2] = {0, 0}, unshaped_[2] = {0, 0};
  sim::WorldState state_;          // the fields Phi reads, copied from the frame
  std::vector<float> phi_, next_;  // Phi per unit of the previous / this frame
};

}  // namespace skyisle::render
