// tests/sim/test_observation_side_frame.cpp — the side-symmetric frame
// (sim/world/side_frame.h): blue observes the battle mirrored in x, so that a policy
// written or trained for red flies blue through to_world_action.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/world/observation_writer.h"
#include "sim/world/side_frame.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::duel_scenario;

int index_of(const ObservationLayout& L, const std::string& name) {
  for (size_t i = 0; i < L.names.size(); ++i)
    if (L.names[i] == name) return int(i);
  return -1;
}

TEST(SideFrame, ActionMirrorFlipsOnlyTheRollRateOfBlue) {
  UavAction a;
  a.roll_rate = 0.25f;
  a.thrust = -0.5f;
  a.radar = 3;
  a.jammer = 11;
  a.attack = 2;
  const UavAction r = to_world_action(a, 0);
  EXPECT_EQ(r.roll_rate, 0.25f);
  const UavAction b = to_world_action(a, 1);
  EXPECT_EQ(b.roll_rate, -0.25f);
  EXPECT_EQ(b.thrust, -0.5f);
  EXPECT_EQ(b.radar, 3);
  EXPECT_EQ(b.jammer, 11);
  EXPECT_EQ(b.attack, 2);
  EXPECT_EQ(to_world_action(b, 1).roll_rate, 0.25f);  // its own inverse
  EXPECT_DOUBLE_EQ(to_team_x(200.0, 800.0, 1), 600.0);
  EXPECT_DOUBLE_EQ(to_team_x(200.0, 800.0, 0), 200.0);
  EXPECT_NEAR(to_team_heading(0.3, 1), kPi - 0.3, 1e-12);
  EXPECT_NEAR(to_team_heading(-0.3, 1), -(kPi - 0.3), 1e-12);
  EXPECT_DOUBLE_EQ(to_team_heading(0.3, 0), 0.3);
}

// A policy that reads only its observation (in its team's frame): turn toward
// the first enemy when seen, else toward the objective; radar on; speed by distance.
UavAction frame_policy(const ObservationLayout& L, const float* o) {
  UavAction a;
  const int es = index_of(L, "enemy[0].seen");
  const int eb = index_of(L, "enemy[0].sin_bearing");
  const int ob = index_of(L, "objective.sin_bearing");
  const int od = index_of(L, "objective.distance");
  const int roll = index_of(L, "own.roll");
  const float target = o[es] > 0.5f ? o[eb] : o[ob];
  a.roll_rate = std::clamp(2.0f * target - 0.5f * o[roll], -1.0f, 1.0f);
  a.thrust = std::clamp(4.0f * o[od] - 0.5f, -1.0f, 1.0f);
  a.radar = 2;
  return a;
}

// Places red unit i at (x, y, psi) and blue unit i at its mirror (W - x, y, pi - psi).
void place_mirrored(Arena& a) {
  const double W = a.scenario().map_size.x;
  const double xs[] = {150, 220, 260}, ys[] = {120, 300, 420}, hs[] = {0.4, -0.7, 2.5};
  for (int u = 0; u < a.team_size(0); ++u) {
    a.place_uav(0, u, {xs[u], ys[u]}, hs[u], 3.0);
    a.place_uav(1, u, {W - xs[u], ys[u]}, kPi - hs[u], 3.0);
  }
}

// Runs the same observation-driven policy on both sides; returns the largest
// deviation from mirror symmetry of positions (u) seen over `steps`. When
// `mirror_actions` is false, blue's actions skip to_world_action (the control).
double run_mirrored(bool mirror_actions, int steps, double* max_obs_diff) {
  Scenario s = duel_scenario(3, 1);
  s.ew.enabled = false;
  Arena a(s);
  a.reset(4);
  place_mirrored(a);
  const double W = s.map_size.x;
  std::vector<UavAction> acts(size_t(a.num_uavs()));
  std::vector<float> ro(512), bo(512);
  double worst = 0, worst_obs = 0;
  for (int st = 0; st < steps && !a.state().done(); ++st) {
    for (int u = 0; u < a.team_size(0); ++u) {
      const UavState& r = a.state().uav(0, u);
      const UavState& b = a.state().uav(1, u);
      worst = std::max({worst, std::abs(double(b.x) - (W - r.x)), std::abs(double(b.y) - r.y)});
      worst = std::max(worst, 50.0 * std::abs(wrap_angle(double(b.heading) - (kPi - r.heading))));
      const auto& L = a.obs_layout(0, r.type);
      a.observe(0, u, ro.data());
      a.observe(1, u, bo.data());
      for (int i = 0; i < L.size; ++i)
        worst_obs = std::max(worst_obs, double(std::abs(ro[size_t(i)] - bo[size_t(i)])));
      acts[size_t(u)] = to_world_action(frame_policy(L, ro.data()), 0);
      const UavAction blue = frame_policy(a.obs_layout(1, b.type), bo.data());
      acts[size_t(a.team_size(0) + u)] = mirror_actions ? to_world_action(blue, 1) : blue;
    }
    a.step(acts);
  }
  if (max_obs_diff) *max_obs_diff = worst_obs;
  return worst;
}

TEST(SideFrame, MirroredScenarioWithMirroredPoliciesGivesMirroredTrajectories) {
  double obs_diff = 1;
  // 80 steps: float rounding (Box2D integrates W - x and x differently) grows
  // through the closed loop, ~1e-3 u by step 80 and visible after ~150.
  const double dev = run_mirrored(true, 80, &obs_diff);
  EXPECT_LT(dev, 0.01);       // u (heading error scaled by 50 u/rad)
  EXPECT_LT(obs_diff, 1e-4);  // blue's picture is red's
  // Control: without the action mirror blue turns the wrong way.
  const double bad = run_mirrored(false, 80, nullptr);
  EXPECT_GT(bad, 5.0);
}

TEST(SideFrame, BlueSeesTheMirroredPicture) {
  Scenario s = duel_scenario(2, 1);
  Arena a(s);
  a.reset(1);
  testing::park_all(a);
  a.place_uav(0, 0, {300, 250}, 0.5, 4.0);   // red fighter
  a.place_uav(1, 0, {340, 270}, 2.0, 4.0);   // blue fighter, 40 u east, 20 u north
  auto acts = testing::idle_actions(a);
  acts[0].radar = 1;
  acts[2].radar = 1;
  a.step(acts);
  const auto& L = a.obs_layout(1, UavType::Fighter);
  std::vector<float> o(size_t(L.size));
  a.observe(1, 0, o.data());
  const UavState& b = a.state().uav(1, 0);
  const UavState& r = a.state().uav(0, 0);
  EXPECT_NEAR(o[size_t(index_of(L, "own.x"))], (800.0 - b.x) / 800.0, 1e-6);
  EXPECT_NEAR(o[size_t(index_of(L, "own.cos_heading"))], -std::cos(b.heading), 1e-6);
  EXPECT_NEAR(o[size_t(index_of(L, "own.sin_heading"))], std::sin(b.heading), 1e-6);
  ASSERT_GT(o[size_t(index_of(L, "enemy[0].seen"))], 0.5f);
  // The bearing to red in blue's frame: mirror the world offset, then rotate
  // by blue's mirrored heading.
  const double dx = -(double(r.x) - b.x), dy = double(r.y) - b.y;
  const double psi = kPi - b.heading;
  const double rel = std::atan2(dy, dx) - psi;
  EXPECT_NEAR(o[size_t(index_of(L, "enemy[0].cos_bearing"))], std::cos(rel), 1e-5);
  EXPECT_NEAR(o[size_t(index_of(L, "enemy[0].sin_bearing"))], std::sin(rel), 1e-5);
  const double relh = (kPi - r.heading) - psi;
  EXPECT_NEAR(o[size_t(index_of(L, "enemy[0].cos_rel_heading"))], std::cos(relh), 1e-5);
  EXPECT_NEAR(o[size_t(index_of(L, "enemy[0].sin_rel_heading"))], std::sin(relh), 1e-5);
}

}  // namespace
}  // namespace skyisle::sim
