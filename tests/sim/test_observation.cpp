// tests/sim/test_observation.cpp — layout sizes, names, normalised values, and
// that enemies come from the team picture only (paper 3.3 (4)-(5)).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/world/observation_writer.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;

int index_of(const ObservationLayout& L, const std::string& name) {
  for (size_t i = 0; i < L.names.size(); ++i)
    if (L.names[i] == name) return int(i);
  return -1;
}

TEST(Observation, LayoutSizesDependOnlyOnTeamSizes) {
  Scenario s = duel_scenario(10, 2);
  const auto f = make_observation_layout(s, 0, UavType::Fighter);
  const auto r = make_observation_layout(s, 0, UavType::Recon);
  EXPECT_EQ(f.size, 15 + 9 * 4 + 10 * 11 + 6);  // 167
  EXPECT_EQ(r.size, 10 + 9 * 4 + 10 * 10 + 6);  // 152
  EXPECT_EQ(int(f.names.size()), f.size);
  EXPECT_EQ(int(r.names.size()), r.size);
  EXPECT_EQ(f.names[size_t(f.enemies + 7)], "enemy[0].attackable");
  EXPECT_EQ(r.names[size_t(r.enemies + 7)], "enemy[0].passive");
  Scenario t = duel_scenario(10, 2);
  t.blue.size = 5;
  const auto fr = make_observation_layout(t, 0, UavType::Fighter);
  const auto fb = make_observation_layout(t, 1, UavType::Fighter);
  EXPECT_EQ(fr.enemy_count, 5);
  EXPECT_EQ(fb.enemy_count, 10);
  EXPECT_EQ(fb.friend_count, 4);
}

TEST(Observation, OwnFriendEnemyObjectiveValues) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  Arena a(s);
  a.reset(1);
  park_all(a);
  a.place_uav(0, 1, {200, 250}, 0.0, 4.0);  // red recon
  a.place_uav(0, 0, {200, 290}, 0.0, 4.0);  // red fighter 40 u north
  a.place_uav(1, 0, {260, 250}, 0.0, 4.0);  // blue fighter 60 u east of the recon
  auto acts = idle_actions(a);
  acts[1].radar = 5;
  a.step(acts);
  const auto& L = a.obs_layout(0, UavType::Recon);
  std::vector<float> o(size_t(a.obs_size(0, 1)));
  a.observe(0, 1, o.data());
  const double diag = std::sqrt(800.0 * 800 + 500.0 * 500);
  EXPECT_FLOAT_EQ(o[0], 1.0f);
  EXPECT_NEAR(o[1], 204.0 / 800, 1e-5);
  EXPECT_NEAR(o[2], 250.0 / 500, 1e-5);
  EXPECT_FLOAT_EQ(o[8], 1.0f);         // radar on
  EXPECT_FLOAT_EQ(o[9], 0.5f);         // frequency 5 / K 10
  const int f0 = L.friends;
  EXPECT_FLOAT_EQ(o[size_t(f0)], 1.0f);
  EXPECT_NEAR(o[size_t(f0 + 1)], 40.0 / diag, 1e-4);
  EXPECT_NEAR(o[size_t(f0 + 2)], 0.0, 1e-4);  // straight left of the heading
  EXPECT_NEAR(o[size_t(f0 + 3)], 1.0, 1e-4);
  const int e0 = L.enemies;
  EXPECT_FLOAT_EQ(o[size_t(e0)], 1.0f);  // seen
  EXPECT_NEAR(o[size_t(e0 + 1)], 60.0 / diag, 1e-4);
  EXPECT_NEAR(o[size_t(e0 + 2)], 1.0, 1e-4);  // dead ahead
  EXPECT_NEAR(o[size_t(e0 + 4)], 1.0, 1e-4);  // same heading
  const int e1 = L.enemies + L.enemy_stride;  // blue recon, unseen: all zero
  for (int k = 0; k < L.enemy_stride; ++k) EXPECT_FLOAT_EQ(o[size_t(e1 + k)], 0.0f);
  const int ob = index_of(L, "objective.distance");
  EXPECT_NEAR(o[size_t(ob)], 196.0 / diag, 1e-4);
  EXPECT_FLOAT_EQ(o[size_t(index_of(L, "objective.inside"))], 0.0f);

  // The fighter view: attackable flag when in range with a missile and no cooldown.
  const auto& F = a.obs_layout(0, UavType::Fighter);
  std::vector<float> of(size_t(a.obs_size(0, 0)));
  a.observe(0, 0, of.data());
  EXPECT_EQ(int(of.size()), F.size);
  EXPECT_FLOAT_EQ(of[size_t(F.enemies + 7)], 1.0f);
  EXPECT_FLOAT_EQ(of[13], 1.0f);  // missiles 4/4
}

TEST(Observation, UnseenEnemiesDoNotLeakTrueState) {
  Scenario s = duel_scenario();
  Arena a(s);
  a.reset(1);
  auto acts = idle_actions(a);
  a.step(acts);  // radars off: nothing in the picture
  std::vector<float> before(size_t(a.obs_size(0, 0))), after(before.size());
  a.observe(0, 0, before.data());
  a.place_uav(1, 0, {10, 10}, 1.0);
  a.place_uav(1, 1, {700, 400}, 2.0);
  a.observe(0, 0, after.data());
  EXPECT_EQ(before, after);
}

TEST(Observation, DeadUnitObservesZeros) {
  Scenario s = duel_scenario();
  Arena a(s);
  a.reset(1);
  park_all(a);
  a.place_uav(0, 0, {100, 200}, 0.0, 4.0);
  a.place_uav(1, 0, {100, 250}, 0.0, 4.0);
  auto acts = idle_actions(a);
  acts[0].radar = 1;
  a.step(acts);
  acts[0].attack = 1;
  a.step(acts);
  ASSERT_FALSE(a.state().uav(1, 0).alive);
  std::vector<float> o(size_t(a.obs_size(1, 0)), 7.0f);
  a.observe(1, 0, o.data());
  for (float v : o) EXPECT_FLOAT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace skyisle::sim
