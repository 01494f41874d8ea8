// tests/sim/world_fixtures.h — small scenarios and helpers for the world tests.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/world/arena.h"
#include "sim/scenario/scenario.h"

namespace skyisle::sim::testing {

// n v n on the default 800 x 500 map with a 160 x 100 rectangular objective at
// the centre. Slots: fighters first, recon last (spawn.h). EW on by default.
inline Scenario duel_scenario(int per_side = 2, int recon = 1) {
  Scenario s = one_island_scenario("test", per_side);
  s.red.recon = s.blue.recon = recon;
  // The world tests check the event rewards of paper Table 1 (plus the capture
  // bonus); the `mission` profile's outcome and shaping terms have their own
  // tests in test_rewards.cpp.
  s.rewards.profile = RewardProfile::Default;
  return s;
}

inline std::vector<UavAction> idle_actions(const Arena& a) {
  return std::vector<UavAction>(size_t(a.num_uavs()));
}

// Parks every uav far from everything, in the map corners' rows, facing +x.
inline void park_all(Arena& a) {
  for (int t = 0; t < 2; ++t)
    for (int u = 0; u < a.team_size(t); ++u)
      a.place_uav(t, u, {40.0 + 30.0 * u, t == 0 ? 20.0 : 480.0}, 0.0);
}

inline int count_events(const WorldState& ws, EventType type, int team = -1) {
  int n = 0;
  for (const Event& e : ws.events)
    if (e.type == type && (team < 0 || e.team == team)) ++n;
  return n;
}

// FNV-1a over the whole dynamic state: positions, hp, tracks, capture, flags.
inline uint64_t state_hash(const WorldState& ws) {
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  for (const UavState& u : ws.uavs) {
    mix(&u.x, 4); mix(&u.y, 4); mix(&u.heading, 4); mix(&u.roll, 4); mix(&u.speed, 4);
    mix(&u.hp, 4); mix(&u.alive, 1); mix(&u.missiles, 2); mix(&u.cooldown, 2);
    mix(&u.radar_range, 4);
  }
  for (int t = 0; t < 2; ++t)
    for (const Track& tr : ws.tracks[t]) {
      mix(&tr.seen, 1); mix(&tr.x, 4); mix(&tr.y, 4); mix(&tr.passive, 1);
    }
  for (float r : ws.episode_reward) mix(&r, 4);
  mix(&ws.step, sizeof ws.step);
  mix(&ws.capture_progress, 4);
  return h;
}

}  // namespace skyisle::sim::testing
