// sim/world/episode.h — the one battle loop: a red and a blue sim::Policy fight one
// episode in an Arena. `skyisle simulate`, `skyisle eval`, behaviour cloning and
// the experiment runner all run battles through run_episode, so the same seed
// and the same policies fight the same battle everywhere.
//
// Seed derivation (the only one; see docs/evaluation.md):
//   episode e of base seed S:   arena seed   = mix_seed(S, e)
//                               red  policy  = mix_seed(arena seed, 101)
//                               blue policy  = mix_seed(arena seed, 202)
// (mix_seed is the splitmix64 combination of sim/world/random.h.) Episode e can be
// re-run alone from the arena seed printed beside it. Behaviour cloning's
// demonstrations pass seeds of their own (rl/behaviour_cloning.cpp), so that
// a warm start never replays the evaluation battles.
#pragma once
#include <cstdint>
#include <functional>
#include <span>

#include "sim/world/action.h"
#include "sim/world/arena.h"
#include "sim/world/metrics.h"
#include "sim/policy/policy.h"

namespace skyisle::sim {

struct EpisodeSeeds {
  uint64_t arena = 0, red = 0, blue = 0;
};
// Episode `episode` (0-based) of base seed `base_seed`.
EpisodeSeeds episode_seeds(uint64_t base_seed, uint64_t episode);

// Called after reset (step == 0, actions empty) and after every step with the
// actions of that step (one per uav slot, red first).
using EpisodeObserver = std::function<void(const Arena& arena, int step, std::span<const UavAction> actions)>;

struct EpisodeResult {
  EpisodeSeeds seeds;
  int winner = -1;             // 0 red, 1 blue, -1 draw
  EpisodeMetrics metrics[2];   // red, blue (final)
};

// The reward table every evaluated battle is scored with (`simulate`, `eval`
// and so `experiment`; docs/evaluation.md "Average reward"): the scenario's own
// table with individual allocation and without the shaping terms (approach,
// hold). Those two are what a training run changes in the scenario it embeds
// (dynamic allocation for rainbow, shaping_gamma = its gamma), so one battle
// scores the same whichever copy of the scenario is used and whatever the
// training reward was.
RewardParams evaluation_rewards(const RewardParams& table);

// Resets `arena` with seeds.arena (and the policies with theirs), then steps
// until the episode ends (the arena enforces the scenario's max_steps: set
// Scenario::max_steps before building the arena to shorten missions).
// Allocates one action buffer per call, none per step.
EpisodeResult run_episode(Arena& arena, Policy& red, Policy& blue, const EpisodeSeeds& seeds,
                          const EpisodeObserver& observer = {});

}  // namespace skyisle::sim
