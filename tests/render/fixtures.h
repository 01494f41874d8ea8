// tests/render/fixtures.h — hand-built scenarios and states for the render tests,
// so scene-builder tests do not depend on the arena's rules.
#pragma once
#include <cmath>
#include <vector>

#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::render::testing {

inline sim::Scenario one_island_scenario(int n = 7) {
  return sim::one_island_scenario("render_test", n, sim::IslandShape::Ellipse);
}

// An L-shaped concave polygon island (area 100*100 - 50*50 = 7500 u^2).
inline sim::Island l_island() {
  sim::Island isl;
  isl.shape = sim::IslandShape::Polygon;
  isl.vertices = {{100, 100}, {200, 100}, {200, 150}, {150, 150}, {150, 200}, {100, 200}};
  return isl;
}

// n v n in two columns; units 0 and 1 of each side are recon, the rest fighters.
inline sim::WorldState battle_state(int n = 7) {
  sim::WorldState w;
  w.step = 42;
  w.team_size[0] = w.team_size[1] = n;
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < n; ++i) {
      sim::UavState u;
      u.team = uint8_t(t);
      u.type = i < 2 ? sim::UavType::Recon : sim::UavType::Fighter;
      u.x = t == 0 ? 250.0f : 550.0f;
      u.y = 100.0f + 45.0f * float(i);
      u.heading = t == 0 ? 0.0f : 3.14159f;
      u.speed = 4;
      u.hp = 100;
      u.alive = true;
      u.missiles = 4;
      u.radar = 1;
      u.radar_range = i < 2 ? 100.0f : 70.0f;
      w.uavs.push_back(u);
    }
    w.tracks[t].assign(size_t(n), sim::Track{});
  }
  w.reward.assign(w.uavs.size(), 0.0f);
  w.episode_reward.assign(w.uavs.size(), 1.0f);
  return w;
}

}  // namespace skyisle::render::testing
