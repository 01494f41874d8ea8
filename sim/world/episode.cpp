// sim/world/episode.cpp — see episode.h.
#include "sim/world/episode.h"

#include <vector>

namespace skyisle::sim {

RewardParams evaluation_rewards(const RewardParams& table) {
  RewardParams r = table;
  r.allocation = RewardAllocation::Individual;
  r.approach = 0.0;
  r.hold = 0.0;
  return r;
}

EpisodeSeeds episode_seeds(uint64_t base_seed, uint64_t episode) {
  EpisodeSeeds s;
  s.arena = mix_seed(base_seed, episode);
  s.red = mix_seed(s.arena, 101);
  s.blue = mix_seed(s.arena, 202);
  return s;
}

EpisodeResult run_episode(Arena& arena, Policy& red, Policy& blue, const EpisodeSeeds& seeds,
                          const EpisodeObserver& observer) {
  arena.reset(seeds.arena);
  red.reset(arena, 0, seeds.red);
  blue.reset(arena, 1, seeds.blue);
  std::vector<UavAction> actions(size_t(arena.num_uavs()));
  const size_t n_red = size_t(arena.team_size(0));
  if (observer) observer(arena, 0, {});
  int step = 0;
  while (!arena.state().done()) {
    std::span<UavAction> all(actions);
    red.act(arena, 0, all.first(n_red));
    blue.act(arena, 1, all.subspan(n_red));
    arena.step(actions);
    ++step;
    if (observer) observer(arena, step, actions);
  }
  EpisodeResult r;
  r.seeds = seeds;
  r.winner = arena.state().winner;
  r.metrics[0] = arena.metrics(0);
  r.metrics[1] = arena.metrics(1);
  return r;
}

}  // namespace skyisle::sim
