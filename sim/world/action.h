// sim/world/action.h — what one UAV does in one step (README "Observations and actions").
#pragma once
#include <cstdint>

#include "sim/world/random.h"

namespace skyisle::sim {

// Discrete heads use 0 for "off/none", so a zero-initialised action is idle-safe.
struct UavAction {
  float roll_rate = 0.0f;   // [-1, 1] roll-rate command (paper 3.2 r_phi)
  float thrust = 0.0f;      // [-1, 1] thrust command (paper 3.2 F); 0 holds speed
  int16_t radar = 0;        // 0 off, 1..K radar on at frequency point k
  int16_t jammer = 0;       // fighters: 0 off, 1..K spot-jam frequency k, K+1 barrage
  int16_t attack = 0;       // fighters: 0 none, 1..N attack enemy slot (n-1)
};

// Sizes of the heads for a scenario (the trainer builds its actor outputs on this).
struct ActionLayout {
  int continuous = 2;       // roll_rate, thrust
  int radar_choices = 11;   // K + 1
  int jammer_choices = 12;  // K + 2 (fighters only)
  int attack_choices = 8;   // N_enemy + 1 (fighters only)
};

// A uniformly random command: continuous commands in [-1, 1], each discrete
// head uniform over its choices; jammer and attack only when `fighter_heads`
// (recon have none). Draws in this order: roll, thrust, radar, jammer, attack
// — the `random` policy, the benchmarks and the tests rely on it.
inline UavAction random_uav_action(Rng& rng, const ActionLayout& layout, bool fighter_heads = true) {
  UavAction a;
  a.roll_rate = rng.uniform(-1.0f, 1.0f);
  a.thrust = rng.uniform(-1.0f, 1.0f);
  a.radar = int16_t(rng.below(uint32_t(layout.radar_choices)));
  if (fighter_heads) {
    a.jammer = int16_t(rng.below(uint32_t(layout.jammer_choices)));
    a.attack = int16_t(rng.below(uint32_t(layout.attack_choices)));
  }
  return a;
}

}  // namespace skyisle::sim
