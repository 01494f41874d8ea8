// sim/world/rewards.h — per-unit rewards of one step (paper Table 1) and their
// allocation modes (README "Rewards", paper 2.1.3).
//
// Raw reward r_i of unit i in a step, from the step's events:
//   +kill           per Kill event where i is the shooter (only fighters shoot)
//   +failed_attack  per InvalidAttack or Miss event of i (failed_attack < 0)
//   +detect         per Detect event of i (an enemy newly entered i's radar)
//   +destroyed      when i is Destroyed (combat or crash)
//   +survive        when the episode ends (terminated or truncated) and i is alive
//   +capture        per alive unit of the capturing team on the Captured step
// Profile `mission` (docs/training.md) changes and adds, with W = ws.winner set
// on the last step (capture, elimination, or the time limit's alive count):
//   +survive        only when i is alive at the end AND i's side did not lose
//   +win / +loss    every unit of the winning / losing side (alive or not) at the end
// and, after allocation, adds to every unit its own potential-based shaping
//   F_i = shaping_gamma * Phi_i(s') - Phi_i(s)   (Ng, Harada & Russell 1999)
//   Phi_i(s) = approach * (1 - min(d_i, D) / D) + hold * progress_i   for alive i,
//   Phi_i = 0 for a dead unit and in a terminal state (terminated, not truncated),
// where d_i = distance of i to the objective's centroid, D = the map diagonal and
// progress_i = the capture progress when i's side holds the objective, else 0.
// Phi(s) is carried in RewardInputs::potential between steps (see reset_potential).
// Allocation:
//   individual: R_i = r_i
//   team:       R_i = (1/M) sum_{j in team} r_j        (M = team size)
//   dynamic:    R_i = D_i + A_i, difference rewards D_i = G - G_{-i} (paper 2.1.3)
//     with G = sum_j r_j. Removing agent i from the step removes its own terms
//     (r_i) and, counterfactually, the teammates' kills that only i's radar made
//     possible (i was the sole friendly radar detecting the target in the
//     picture the shot was validated on), and the capture if i was the only
//     friendly unit inside the zone:
//       D_i = r_i + kill * #(teammate kills of targets detected by i alone)
//                 + capture * (alive - 1)   [i alone inside on the Captured step]
//     Assist A_i = assist * #(teammate kills of targets that i detected together
//     with other friendly radars), the "detections enabled a kill" credit.
#pragma once
#include <cstdint>
#include <span>

#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

struct RewardInputs {
  std::span<const Event> events;     // this step's events
  bool episode_end = false;          // terminated or truncated on this step
  // detected[slot * stride + e]: uav `slot`'s own radar held enemy e in the
  // picture that shots of this step were validated on (dynamic mode only).
  std::span<const uint8_t> detected;
  int stride = 0;
  // inside[slot]: the uav is inside the objective zone this step (dynamic mode).
  std::span<const uint8_t> inside;
  // Shaping (profile `mission`): the objective's centroid and the map diagonal;
  // potential[slot] holds Phi_i(s) on entry and gets Phi_i(s') on return.
  bool has_objective = false;
  Vec2 objective{};
  double diagonal = 1.0;
  std::span<float> potential;
};

// Phi_i of the current state for every slot (0 outside `mission` or without an
// objective). Call at episode reset so the first step's shaping is exact.
void reset_potential(const RewardParams& p, const WorldState& ws, const RewardInputs& in,
                     std::span<float> potential);

// raw: scratch of num_uavs floats (gets r_i); out: num_uavs allocated rewards.
void compute_rewards(const RewardParams& p, const WorldState& ws, const RewardInputs& in,
                     std::span<float> raw, std::span<float> out);

}  // namespace skyisle::sim
