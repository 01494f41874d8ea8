// tests/sim/test_rewards.cpp — each paper Table 1 reward, the allocation modes,
// metrics (average reward, preservation) and termination vs truncation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/world/rewards.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;

// 3 v 3 world state with everyone alive.
WorldState three_v_three() {
  WorldState ws;
  ws.team_size[0] = ws.team_size[1] = 3;
  ws.uavs.resize(6);
  for (int s = 0; s < 6; ++s) {
    ws.uavs[size_t(s)].alive = true;
    ws.uavs[size_t(s)].team = uint8_t(s / 3);
  }
  return ws;
}

Event ev(EventType t, int team, int unit, int target) {
  Event e;
  e.type = t;
  e.team = uint8_t(team);
  e.unit = int16_t(unit);
  e.target = int16_t(target);
  return e;
}

TEST(Rewards, EachTable1EventIndividually) {
  WorldState ws = three_v_three();
  ws.uavs[4].alive = false;  // blue 1 destroyed this step
  std::vector<Event> events = {ev(EventType::Kill, 0, 0, 1),     ev(EventType::Destroyed, 1, 1, 0),
                               ev(EventType::InvalidAttack, 0, 1, 2), ev(EventType::Miss, 0, 2, 0),
                               ev(EventType::Detect, 1, 0, 2),   ev(EventType::Detect, 1, 0, 1)};
  RewardParams p;
  std::vector<float> raw(6), out(6);
  RewardInputs in;
  in.events = events;
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);    // kill
  EXPECT_FLOAT_EQ(out[1], -1.0f);   // invalid attack
  EXPECT_FLOAT_EQ(out[2], -1.0f);   // missed attack
  EXPECT_FLOAT_EQ(out[3], 2.0f);    // two new detections
  EXPECT_FLOAT_EQ(out[4], -14.0f);  // destroyed
  EXPECT_FLOAT_EQ(out[5], 0.0f);
  in.episode_end = true;            // alive at the end: +14 each, not the dead one
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 15.0f);
  EXPECT_FLOAT_EQ(out[4], -14.0f);
  EXPECT_FLOAT_EQ(out[5], 14.0f);
}

TEST(Rewards, CaptureRewardAndTable1Profile) {
  WorldState ws = three_v_three();
  ws.uavs[1].alive = false;
  std::vector<Event> events = {ev(EventType::Captured, 0, -1, -1)};
  std::vector<float> raw(6), out(6);
  RewardInputs in;
  in.events = events;
  RewardParams p;
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 14.0f);
  EXPECT_FLOAT_EQ(out[1], 0.0f);  // dead units get no capture reward
  EXPECT_FLOAT_EQ(out[3], 0.0f);
  p.capture = 0.0;                // what the `table1` profile sets
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
}

TEST(Rewards, TeamModeGivesTheTeamMean) {
  WorldState ws = three_v_three();
  std::vector<Event> events = {ev(EventType::Kill, 0, 0, 1), ev(EventType::Detect, 0, 1, 1),
                               ev(EventType::Detect, 0, 2, 1), ev(EventType::InvalidAttack, 1, 0, 0)};
  RewardParams p;
  p.allocation = RewardAllocation::Team;
  std::vector<float> raw(6), out(6);
  RewardInputs in;
  in.events = events;
  compute_rewards(p, ws, in, raw, out);
  for (int s = 0; s < 3; ++s) EXPECT_FLOAT_EQ(out[size_t(s)], 1.0f);       // (1+1+1)/3
  for (int s = 3; s < 6; ++s) EXPECT_FLOAT_EQ(out[size_t(s)], -1.0f / 3);  // -1/3
}

TEST(Rewards, DynamicModeCreditsSoleDetectorAndAssists) {
  WorldState ws = three_v_three();
  // Red 0 kills blue 1. Red 1 alone detected blue 1 -> counterfactual kill credit.
  std::vector<Event> events = {ev(EventType::Kill, 0, 0, 1)};
  std::vector<uint8_t> det(6 * 3, 0);
  det[1 * 3 + 1] = 1;
  RewardParams p;
  p.allocation = RewardAllocation::Dynamic;
  std::vector<float> raw(6), out(6);
  RewardInputs in;
  in.events = events;
  in.detected = det;
  in.stride = 3;
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);  // own kill
  EXPECT_FLOAT_EQ(out[1], 1.0f);  // D_1 = G - G_{-1}: the kill needs red 1's radar
  EXPECT_FLOAT_EQ(out[2], 0.0f);
  det[2 * 3 + 1] = 1;              // red 2 also detected it: both only assist
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[1], 0.5f);
  EXPECT_FLOAT_EQ(out[2], 0.5f);
  // Sole unit inside on the capture step: the capture of all alive teammates.
  std::vector<Event> cap = {ev(EventType::Captured, 0, -1, -1)};
  std::vector<uint8_t> inside(6, 0);
  inside[2] = 1;
  in.events = cap;
  in.inside = inside;
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[2], 14.0f + 14.0f * 2);
  EXPECT_FLOAT_EQ(out[0], 14.0f);
}

// The profile of the paper's reward (plus the capture bonus): no outcome terms, no shaping.
RewardParams default_profile() {
  RewardParams p;
  p.profile = RewardProfile::Default;
  p.win = p.loss = p.approach = p.hold = 0.0;
  return p;
}

TEST(Rewards, MissionPaysTheOutcomeToEveryUnitAndSurvivalOnlyToTheWinner) {
  WorldState ws = three_v_three();
  ws.uavs[1].alive = false;  // a dead red unit
  ws.uavs[5].alive = false;  // a dead blue unit
  ws.winner = 0;
  ws.terminated = true;
  RewardParams p;            // mission: win +20, loss -20, survive +14
  ASSERT_EQ(p.profile, RewardProfile::Mission);
  std::vector<float> raw(6), out(6);
  RewardInputs in;
  in.episode_end = true;
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 34.0f);   // alive winner: survive + win
  EXPECT_FLOAT_EQ(out[1], 20.0f);   // dead winner: win only
  EXPECT_FLOAT_EQ(out[3], -20.0f);  // alive loser: loss, no survival
  EXPECT_FLOAT_EQ(out[5], -20.0f);  // dead loser: loss
  ws.winner = -1;                   // a draw: survival for both, no outcome term
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 14.0f);
  EXPECT_FLOAT_EQ(out[1], 0.0f);
  EXPECT_FLOAT_EQ(out[3], 14.0f);
  ws.winner = 0;                    // the other profiles keep the paper's survival for all
  compute_rewards(default_profile(), ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 14.0f);
  EXPECT_FLOAT_EQ(out[1], 0.0f);
  EXPECT_FLOAT_EQ(out[3], 14.0f);
}

TEST(Rewards, MissionShapingIsGammaPhiNextMinusPhi) {
  WorldState ws = three_v_three();
  for (auto& u : ws.uavs) u.x = u.y = 0;
  ws.uavs[0].x = 300;               // red 0: 300 from the objective at (0, 0)
  ws.uavs[3].y = 500;               // blue 0: 500 away
  ws.uavs[5].alive = false;         // blue 2 dead: Phi = 0
  ws.capture_holder = 0;
  ws.capture_progress = 0.5f;
  RewardParams p;
  p.approach = 10;
  p.hold = 10;
  p.shaping_gamma = 0.5;
  std::vector<float> potential = {4, 0, 0, 1, 0, 3};
  std::vector<float> raw(6), out(6);
  RewardInputs in;
  in.has_objective = true;
  in.diagonal = 1000;
  in.potential = potential;
  compute_rewards(p, ws, in, raw, out);
  // red 0: Phi' = 10 (1 - 0.3) + 10 * 0.5 = 12 -> 0.5 * 12 - 4 = 2
  EXPECT_FLOAT_EQ(out[0], 2.0f);
  EXPECT_FLOAT_EQ(potential[0], 12.0f);
  // red 1 at the centre: Phi' = 10 + 5 = 15 -> 7.5
  EXPECT_FLOAT_EQ(out[1], 7.5f);
  // blue 0: Phi' = 10 (1 - 0.5) = 5, no progress (red holds) -> 2.5 - 1
  EXPECT_FLOAT_EQ(out[3], 1.5f);
  // blue 2 died: Phi' = 0 -> -3
  EXPECT_FLOAT_EQ(out[5], -3.0f);
  EXPECT_FLOAT_EQ(potential[5], 0.0f);
  // A terminal state has Phi = 0: the whole stored potential is given back.
  ws.terminated = true;
  compute_rewards(p, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], -12.0f);
  EXPECT_FLOAT_EQ(potential[0], 0.0f);
  // Outside `mission` there is no shaping even with weights set.
  potential = {4, 0, 0, 1, 0, 3};
  ws.terminated = false;
  RewardParams d = p;
  d.profile = RewardProfile::Default;
  compute_rewards(d, ws, in, raw, out);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  EXPECT_FLOAT_EQ(potential[0], 4.0f);
}

TEST(Rewards, MissionShapingTelescopesOverAnArenaEpisode) {
  // With gamma = 1 and only the approach term, the rewards of an episode that
  // ends by the time limit sum to Phi(s_T) - Phi(s_0): nothing else is paid.
  Scenario s = duel_scenario();
  s.max_steps = 40;
  RewardParams& p = s.rewards;
  p.profile = RewardProfile::Mission;
  p.kill = p.failed_attack = p.detect = p.destroyed = p.survive = p.capture = 0.0;
  p.win = p.loss = p.hold = 0.0;
  p.approach = 10.0;
  p.shaping_gamma = 1.0;
  Arena a(s);
  a.reset(3);
  auto acts = idle_actions(a);
  for (auto& x : acts) x.thrust = 1.0f;
  const Vec2 c{s.islands[0].center};
  const double D = std::hypot(s.map_size.x, s.map_size.y);
  auto phi = [&](const UavState& u) {
    return u.alive ? 10.0 * (1.0 - std::min(std::hypot(u.x - c.x, u.y - c.y), D) / D) : 0.0;
  };
  std::vector<double> phi0;
  for (const auto& u : a.state().uavs) phi0.push_back(phi(u));
  while (!a.state().done()) a.step(acts);
  ASSERT_TRUE(a.state().truncated);
  for (size_t i = 0; i < phi0.size(); ++i) {
    const double expect = phi(a.state().uavs[i]) - phi0[i];
    EXPECT_NEAR(a.state().episode_reward[i], expect, 1e-4) << "uav " << i;
    EXPECT_GT(std::abs(expect), 0.01) << "the unit must have moved relative to the objective";
  }
}

TEST(Rewards, TruncationAtMaxStepsIsNotTermination) {
  Scenario s = duel_scenario();
  s.rewards = default_profile();
  s.max_steps = 5;
  Arena a(s);
  a.reset(1);
  park_all(a);
  auto acts = idle_actions(a);
  for (int i = 0; i < 4; ++i) {
    a.step(acts);
    EXPECT_FALSE(a.state().done());
  }
  a.step(acts);
  const WorldState& ws = a.state();
  EXPECT_TRUE(ws.truncated);
  EXPECT_FALSE(ws.terminated);
  EXPECT_EQ(ws.end_reason, EndReason::TimeLimit);
  EXPECT_EQ(ws.winner, -1);  // equal survivors: draw
  for (float r : ws.reward) EXPECT_FLOAT_EQ(r, 14.0f);
  EXPECT_EQ(a.metrics(0).outcome, Outcome::Draw);
  EXPECT_DOUBLE_EQ(a.metrics(0).average_reward, 14.0);
  EXPECT_DOUBLE_EQ(a.metrics(0).preservation, 1.0);
  EXPECT_EQ(a.metrics(0).length, 5);
  // After done(), step() is a no-op.
  a.step(acts);
  EXPECT_EQ(a.state().step, 5);
}

TEST(Rewards, EliminationTerminatesAndPreservationCounts) {
  Scenario s = duel_scenario(2, 1);
  s.rewards = default_profile();
  s.max_steps = 100;
  Arena a(s);
  a.reset(1);
  park_all(a);
  auto acts = idle_actions(a);
  // Red fighter kills blue fighter then blue recon.
  a.place_uav(0, 0, {100, 200}, 0.0, 4.0);
  a.place_uav(1, 0, {100, 250}, 0.0, 4.0);
  a.place_uav(1, 1, {100, 150}, 0.0, 4.0);
  acts[0].radar = 1;
  a.step(acts);
  acts[0].attack = 1;
  a.step(acts);
  EXPECT_FALSE(a.state().uav(1, 0).alive);
  EXPECT_FALSE(a.state().done());
  for (int i = 0; i < 5; ++i) {
    acts[0].attack = int16_t(a.state().uav(0, 0).cooldown == 1 ? 2 : 0);
    a.step(acts);
  }
  const WorldState& ws = a.state();
  ASSERT_TRUE(ws.terminated);
  EXPECT_FALSE(ws.truncated);
  EXPECT_EQ(ws.end_reason, EndReason::Elimination);
  EXPECT_EQ(ws.winner, 0);
  const auto red = a.metrics(0), blue = a.metrics(1);
  EXPECT_EQ(red.kills, 2);
  EXPECT_EQ(blue.losses, 2);
  EXPECT_DOUBLE_EQ(red.preservation, 1.0);
  EXPECT_DOUBLE_EQ(blue.preservation, 0.0);
  // Red: fighter +2 detect, +2 kill, +14; recon +14 -> (18 + 14) / 2 = 16.
  EXPECT_DOUBLE_EQ(red.average_reward, 16.0);
  EXPECT_DOUBLE_EQ(blue.average_reward, -14.0);
  EXPECT_EQ(red.outcome, Outcome::Win);
}

}  // namespace
}  // namespace skyisle::sim
