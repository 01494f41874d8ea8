// tests/sim/test_arena.cpp — spawn (paper 4.3), walls, crashes, collisions,
// determinism, no allocation per step, broad-phase sensing equals all pairs.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "sim/scenario/spawn.h"
#include "tests/sim/world_fixtures.h"

// Counting allocator for the no-allocation test; counts only while armed.
namespace {
std::atomic<bool> g_count_allocs{false};
std::atomic<long> g_allocs{0};
}  // namespace
void* operator new(std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) g_allocs.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace skyisle::sim {
namespace {

using testing::count_events;
using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;
using testing::state_hash;

void random_actions(Rng& r, std::vector<UavAction>& acts, int attack_choices) {
  ActionLayout layout;  // K = 10 frequency points
  layout.attack_choices = attack_choices;
  for (auto& x : acts) x = random_uav_action(r, layout);
}

uint64_t run_random(Arena& a, uint64_t seed, int steps) {
  a.reset(seed);
  Rng r(seed * 7 + 1);
  auto acts = idle_actions(a);
  for (int i = 0; i < steps && !a.state().done(); ++i) {
    random_actions(r, acts, a.team_size(1) + 1);
    a.step(acts);
  }
  return state_hash(a.state());
}

TEST(Arena, SpawnIsMirrorIdenticalAndJitteredWithinRadius) {
  Scenario s = duel_scenario(7, 2);
  Arena a(s);
  a.reset(42);
  const WorldState& ws = a.state();
  const Vec2 cr = s.spawn_center(0), cb = s.spawn_center(1);
  std::vector<Vec2> off(7);
  formation_offsets(s.red, off);
  for (int u = 0; u < 7; ++u) {
    const auto& r = ws.uav(0, u);
    const auto& b = ws.uav(1, u);
    EXPECT_NEAR(r.x - cr.x, -(b.x - cb.x), 1e-4) << u;
    EXPECT_NEAR(r.y, b.y, 1e-4) << u;
    EXPECT_FLOAT_EQ(r.heading, 0.0f);
    EXPECT_NEAR(b.heading, kPi, 1e-6);
    EXPECT_EQ(r.type, u >= 5 ? UavType::Recon : UavType::Fighter);
    EXPECT_LE(std::hypot(r.x - (cr.x + off[size_t(u)].x), r.y - (cr.y + off[size_t(u)].y)),
              s.red.spawn_radius + 1e-3);
    EXPECT_EQ(r.missiles, u >= 5 ? 0 : 4);
    EXPECT_FLOAT_EQ(r.hp, 100.0f);
  }
  // Recon at the centre of the formation.
  EXPECT_NEAR(off[5].x, 0.0, 1e-12);
  EXPECT_NEAR(off[5].y + off[6].y, 0.0, 1e-12);
  // Different seed, different jitter.
  Arena b(s);
  b.reset(43);
  EXPECT_NE(b.state().uav(0, 0).x, ws.uav(0, 0).x);
}

TEST(Arena, DeterministicHashAcrossArenasAndResets) {
  Scenario s = duel_scenario(10, 2);
  Arena a(s), b(s);
  const uint64_t ha = run_random(a, 2024, 600);
  const uint64_t hb = run_random(b, 2024, 600);
  EXPECT_EQ(ha, hb);
  run_random(b, 7, 300);  // a different history in between
  EXPECT_EQ(run_random(b, 2024, 600), ha);
  EXPECT_NE(run_random(a, 2025, 600), ha);
  // reset(seed) twice gives the same initial state.
  a.reset(99);
  const uint64_t h0 = state_hash(a.state());
  a.reset(5);
  a.reset(99);
  EXPECT_EQ(state_hash(a.state()), h0);
}

TEST(Arena, MapWallKeepsUavsInsideAlive) {
  Scenario s = duel_scenario();
  Arena a(s);
  a.reset(1);
  park_all(a);
  a.place_uav(0, 0, {790, 250}, 0.0, 6.0);  // flying straight at the east wall
  auto acts = idle_actions(a);
  acts[0].thrust = 1.0f;
  for (int i = 0; i < 20; ++i) a.step(acts);
  const auto& u = a.state().uav(0, 0);
  EXPECT_TRUE(u.alive);
  EXPECT_LE(u.x, 800.0f - 3.0f + 1e-3f);
  EXPECT_GE(u.x, 790.0f);
  EXPECT_EQ(count_events(a.state(), EventType::Crash), 0);
}

TEST(Arena, SolidIslandCrashDestroysTheUav) {
  Scenario s = duel_scenario();
  Island rock;
  rock.shape = IslandShape::Ellipse;
  rock.center = {200, 100};
  rock.size = {40, 40};
  rock.solid = true;
  s.islands.push_back(rock);
  Arena a(s);
  a.reset(1);
  park_all(a);
  a.place_uav(0, 0, {160, 100}, 0.0, 6.0);
  auto acts = idle_actions(a);
  int crash_step = -1;
  for (int i = 0; i < 10; ++i) {
    a.step(acts);
    if (count_events(a.state(), EventType::Crash) == 1) {
      crash_step = a.state().step;
      EXPECT_EQ(count_events(a.state(), EventType::Destroyed), 1);
      EXPECT_FLOAT_EQ(a.state().reward[0], -14.0f);
      break;
    }
  }
  // Edge at x = 180 (minus quasi 0), radius 3: touching once x >= 177, step 4 (x 184).
  EXPECT_GE(crash_step, 3);
  EXPECT_LE(crash_step, 4);
  EXPECT_FALSE(a.state().uav(0, 0).alive);
  EXPECT_EQ(a.metrics(0).losses, 1);
  // Non-solid islands are overflown.
  EXPECT_TRUE(a.state().uav(0, 1).alive);
}

TEST(Arena, UavCollisionsAreSwitchable) {
  for (bool on : {false, true}) {
    Scenario s = duel_scenario();
    s.combat.uav_collisions = on;
    Arena a(s);
    a.reset(1);
    park_all(a);
    a.place_uav(0, 0, {100, 300}, 0.0, 4.0);
    a.place_uav(1, 0, {130, 300}, kPi, 4.0);  // head-on
    auto acts = idle_actions(a);
    double min_d = 1e9;
    for (int i = 0; i < 8; ++i) {
      a.step(acts);
      const auto &r = a.state().uav(0, 0), &b = a.state().uav(1, 0);
      min_d = std::min(min_d, std::hypot(double(r.x) - b.x, double(r.y) - b.y));
    }
    if (on) EXPECT_GT(min_d, 5.0);   // two 3 u radii: bodies cannot pass through
    else EXPECT_LT(min_d, 3.0);      // overflying each other
  }
}

TEST(Arena, StepDoesNotAllocate) {
  Scenario s = duel_scenario(10, 2);
  Island rock;
  rock.center = {200, 100};
  rock.size = {40, 40};
  rock.solid = true;
  s.islands.push_back(rock);
  s.sensing.comm_delay_steps = 2;
  Arena a(s);
  a.reset(3);
  Rng r(5);
  auto acts = idle_actions(a);
  std::vector<float> obs(size_t(a.obs_size(0, 0)));
  for (int i = 0; i < 50; ++i) {  // warm up Box2D's pools
    random_actions(r, acts, 11);
    a.step(acts);
  }
  g_allocs = 0;
  g_count_allocs = true;
  for (int i = 0; i < 500 && !a.state().done(); ++i) {
    random_actions(r, acts, 11);
    a.step(acts);
    a.observe(0, 0, obs.data());
  }
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
}

TEST(Arena, BroadPhaseSensingMatchesAllPairs) {
  // 20 v 20 uses b2World::QueryAABB; compare with the same geometry at 15 v 15
  // would change the world, so check against the sensing rule directly instead.
  Scenario s = duel_scenario(20, 2);
  s.red.spawn_center = Vec2{350, 250};
  s.blue.spawn_center = Vec2{450, 250};
  Arena a(s);
  a.reset(11);
  Rng r(3);
  auto acts = idle_actions(a);
  int checked = 0;
  for (int i = 0; i < 40; ++i) {
    random_actions(r, acts, 1);  // no attacks
    for (auto& x : acts) x.jammer = 0;
    a.step(acts);
    const WorldState& ws = a.state();
    for (int e = 0; e < 20; ++e) {
      bool expect = false;
      const auto& en = ws.uav(1, e);
      for (int u = 0; u < 20; ++u) {
        const auto& me = ws.uav(0, u);
        if (!me.alive || me.radar == 0 || !en.alive) continue;
        expect |= std::hypot(double(en.x) - me.x, double(en.y) - me.y) <= me.radar_range;
      }
      EXPECT_EQ(ws.tracks[0][size_t(e)].seen, expect) << "step " << i << " enemy " << e;
      checked += expect;
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace skyisle::sim
