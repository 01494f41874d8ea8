// tests/sim/test_policy.cpp — the scripted policies on the real arena: idle,
// random, and the rule-based expert (paper 3.3) against them and itself (it
// beats idle and random, rule vs rule is about even; README "Rule-based expert"),
// plus the expert's single rules on hand-made states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/world/flight.h"
#include "sim/policy/policy.h"
#include "sim/policy/policy_rule.h"
#include "sim/policy/steering.h"

namespace skyisle::sim {
namespace {

// scenarios/default.json; the same scenario built in code if the file is absent.
Scenario default_scenario() {
  const ScenarioLoad load = load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/default.json");
  if (load.scenario) return *load.scenario;
  Scenario s;
  s.name = "default";
  Island isl;
  isl.shape = IslandShape::Rectangle;
  isl.size = {160, 100};
  isl.quasi = 0.15;
  isl.quasi_seed = 12;
  isl.objective = true;
  s.islands.push_back(isl);
  return s;
}

struct BattleStats {
  int red_wins = 0, blue_wins = 0, draws = 0;
  int captures = 0, eliminations = 0, timeouts = 0;
  double mean_length = 0;
  int red_failed_attacks = 0;
  int red_losses = 0;
};

BattleStats battle(const Scenario& s, const char* red, const char* blue, int episodes, uint64_t seed) {
  Arena arena(s);
  auto pr = make_policy(red);
  auto pb = make_policy(blue);
  std::vector<UavAction> actions(size_t(arena.num_uavs()));
  const int n0 = arena.team_size(0);
  BattleStats st;
  long total = 0;
  for (int e = 0; e < episodes; ++e) {
    arena.reset(mix_seed(seed, uint64_t(e)));
    pr->reset(arena, 0, mix_seed(seed, 1000 + uint64_t(e)));
    pb->reset(arena, 1, mix_seed(seed, 2000 + uint64_t(e)));
    while (!arena.state().done()) {
      pr->act(arena, 0, std::span<UavAction>(actions.data(), size_t(n0)));
      pb->act(arena, 1, std::span<UavAction>(actions.data() + n0, actions.size() - size_t(n0)));
      arena.step(actions);
    }
    const WorldState& w = arena.state();
    if (w.winner == 0) {
      ++st.red_wins;
    } else if (w.winner == 1) {
      ++st.blue_wins;
    } else {
      ++st.draws;
    }
    st.captures += w.end_reason == EndReason::Capture;
    st.eliminations += w.end_reason == EndReason::Elimination;
    st.timeouts += w.end_reason == EndReason::TimeLimit;
    total += w.step;
    const EpisodeMetrics m = arena.metrics(0);
    st.red_failed_attacks += m.failed_attacks;
    st.red_losses += m.losses;
  }
  st.mean_length = double(total) / episodes;
  std::printf("[battle] %s vs %s, %d episodes: red %d / draw %d / blue %d; capture %d, "
              "elimination %d, time limit %d; mean length %.1f steps; red failed attacks %d, "
              "red losses %d\n",
              red, blue, episodes, st.red_wins, st.draws, st.blue_wins, st.captures,
              st.eliminations, st.timeouts, st.mean_length, st.red_failed_attacks, st.red_losses);
  return st;
}

constexpr int kEpisodes = 100;

TEST(PolicyFactory, KnowsTheScriptedPolicies) {
  EXPECT_STREQ(make_policy("idle")->name(), "idle");
  EXPECT_STREQ(make_policy("random")->name(), "random");
  EXPECT_STREQ(make_policy("rule")->name(), "rule");
  EXPECT_STREQ(make_policy("rule-capture")->name(), "rule-capture");
  EXPECT_EQ(make_policy("nope"), nullptr);
  EXPECT_STREQ(scripted_policy_names(), "idle, random, rule, rule-capture");
}

TEST(IdlePolicy, AllHeadsZeroRadarOff) {
  Arena arena(default_scenario());
  arena.reset(1);
  auto p = make_policy("idle");
  p->reset(arena, 0, 1);
  std::vector<UavAction> a(7, UavAction{0.5f, 0.5f, 3, 3, 3});
  p->act(arena, 0, a);
  for (const UavAction& x : a) {
    EXPECT_EQ(x.roll_rate, 0.0f);
    EXPECT_EQ(x.thrust, 0.0f);
    EXPECT_EQ(x.radar, 0);
    EXPECT_EQ(x.jammer, 0);
    EXPECT_EQ(x.attack, 0);
  }
}

TEST(RandomPolicy, UniformHeadsInRangeAndSeeded) {
  const Scenario s = default_scenario();
  Arena arena(s);
  arena.reset(1);
  auto p = make_policy("random");
  auto q = make_policy("random");
  p->reset(arena, 0, 42);
  q->reset(arena, 0, 42);
  std::vector<UavAction> a(7), b(7);
  std::vector<int> radar_hist(11, 0), attack_hist(8, 0), jam_hist(12, 0);
  double sum_roll = 0;
  int n = 0;
  for (int t = 0; t < 2000; ++t) {
    p->act(arena, 0, a);
    q->act(arena, 0, b);
    for (int i = 0; i < 7; ++i) {
      ASSERT_EQ(a[size_t(i)].roll_rate, b[size_t(i)].roll_rate);
      ASSERT_EQ(a[size_t(i)].attack, b[size_t(i)].attack);
      ASSERT_GE(a[size_t(i)].roll_rate, -1.0f);
      ASSERT_LE(a[size_t(i)].roll_rate, 1.0f);
      ASSERT_GE(a[size_t(i)].thrust, -1.0f);
      ASSERT_LE(a[size_t(i)].thrust, 1.0f);
      sum_roll += a[size_t(i)].roll_rate;
      ++n;
      ++radar_hist[size_t(a[size_t(i)].radar)];
      if (i < 5) {
        ++attack_hist[size_t(a[size_t(i)].attack)];
        ++jam_hist[size_t(a[size_t(i)].jammer)];
      } else {
        EXPECT_EQ(a[size_t(i)].attack, 0);  // recon: no weapon, no jammer
        EXPECT_EQ(a[size_t(i)].jammer, 0);
      }
    }
  }
  EXPECT_NEAR(sum_roll / n, 0.0, 0.03);  // uniform on [-1, 1]: mean 0
  // Every choice appears, each near its 1/choices share.
  for (int c : radar_hist) EXPECT_NEAR(c / 14000.0, 1.0 / 11, 0.02);
  for (int c : attack_hist) EXPECT_NEAR(c / 10000.0, 1.0 / 8, 0.02);
  for (int c : jam_hist) EXPECT_NEAR(c / 10000.0, 1.0 / 12, 0.02);
}

TEST(Steering, ReachesDesiredHeadingWithoutOvershoot) {
  const Scenario s = default_scenario();
  const SteeringLimits lim = steering_limits(s, UavType::Fighter);
  UavState u;
  u.type = UavType::Fighter;
  u.alive = true;
  u.speed = 4;
  const double target = kPi / 2;  // a 90 degree left turn
  int settled = -1;
  double max_over = 0;
  for (int t = 0; t < 40; ++t) {
    UavAction a;
    steer(u, target, 6.0, lim, a);
    if (t == 0) {
      EXPECT_GT(a.roll_rate, 0.9f);  // left turn = positive roll (flight.h)
    }
    advance_flight(u, a.roll_rate, a.thrust, s.fighter, s.flight);
    max_over = std::max(max_over, double(u.heading) - target);
    if (settled < 0 && std::abs(u.heading - target) < 0.02) settled = t;
  }
  // 90 degrees at <= 0.26 rad/step needs >= 6 steps; the roll lag adds a few.
  EXPECT_GE(settled, 5);
  EXPECT_LE(settled, 14);
  EXPECT_LT(max_over, 0.05);
  EXPECT_NEAR(u.heading, target, 0.01);
  EXPECT_NEAR(u.speed, 6.0, 1e-5);  // thrust brought it to max speed
  EXPECT_NEAR(u.roll, 0.0, 0.02);   // level again
}

TEST(Steering, EdgeRepulsionPointsIntoTheMap) {
  const Vec2 map{800, 500};
  const Vec2 r = edge_repulsion({10, 250}, map, 50);
  EXPECT_NEAR(r.x, 0.8, 1e-12);
  EXPECT_NEAR(r.y, 0.0, 1e-12);
  const Vec2 c = edge_repulsion({790, 495}, map, 50);
  EXPECT_NEAR(c.x, -0.8, 1e-12);
  EXPECT_NEAR(c.y, -0.9, 1e-12);
  EXPECT_EQ(edge_repulsion({400, 250}, map, 50), (Vec2{0, 0}));
  const Polygon square{{100, 100}, {200, 100}, {200, 200}, {100, 200}};
  const Vec2 t = terrain_repulsion({90, 150}, std::span<const Polygon>(&square, 1), 20);
  EXPECT_NEAR(t.x, -0.5, 1e-12);  // 10 u west of the west edge, margin 20
  EXPECT_NEAR(t.y, 0.0, 1e-12);
}

// A hand-made 2 v 2 world for single rules: red fighter 0 and recon 1, blue
// fighter 0 and recon 1.
struct SmallWorld {
  Scenario s;
  WorldState w;
  RulePolicy rule;
  explicit SmallWorld(RuleParams p = {}) : rule(p) {
    s.red.size = s.blue.size = 2;
    s.red.recon = s.blue.recon = 1;
    Island isl;
    isl.objective = true;
    s.islands.push_back(isl);
    w.team_size[0] = w.team_size[1] = 2;
    w.uavs.resize(4);
    for (int i = 0; i < 4; ++i) {
      UavState& u = w.uavs[size_t(i)];
      u.team = uint8_t(i / 2);
      u.type = i % 2 == 0 ? UavType::Fighter : UavType::Recon;
      u.alive = true;
      u.speed = 6;
      u.hp = 100;
      u.missiles = u.type == UavType::Fighter ? 4 : 0;
    }
    w.tracks[0].resize(2);
    w.tracks[1].resize(2);
    rule.reset(s, 0, 9);
  }
  UavState& red(int i) { return w.uavs[size_t(i)]; }
  UavState& blue(int i) { return w.uavs[size_t(2 + i)]; }
  void see(int e, double x, double y, float heading = 0) {
    Track& t = w.tracks[0][size_t(e)];
    t.seen = true;
    t.x = float(x);
    t.y = float(y);
    t.heading = heading;
    t.last_seen_step = int16_t(w.step);
  }
  std::vector<UavAction> act() {
    std::vector<UavAction> a(2);
    rule.act(s, w, 0, a);
    return a;
  }
};

TEST(RulePolicy, AttacksOnlyWhatTheTeamPictureHolds) {
  SmallWorld sw;
  sw.red(0).x = 300;
  sw.red(0).y = 250;
  sw.red(1).x = 250;
  sw.red(1).y = 250;
  sw.blue(0).x = 400;  // 100 u away, in weapon range, but not in the picture
  sw.blue(0).y = 250;
  EXPECT_EQ(sw.act()[0].attack, 0);
  sw.w.step = 1;
  sw.see(0, 400, 250);
  EXPECT_EQ(sw.act()[0].attack, 1);  // enemy slot 0 -> attack head 1
  // Cooldown 2 is still 1 at validation (Arena decrements first): no shot.
  sw.red(0).cooldown = 2;
  sw.w.step = 2;
  sw.see(0, 400, 250);
  EXPECT_EQ(sw.act()[0].attack, 0);
  sw.red(0).cooldown = 1;  // 0 at validation: may fire
  sw.w.step = 3;
  sw.see(0, 400, 250);
  EXPECT_EQ(sw.act()[0].attack, 1);
  // Out of missiles: never fires (a failed attack).
  sw.red(0).missiles = 0;
  sw.w.step = 4;
  sw.see(0, 400, 250);
  EXPECT_EQ(sw.act()[0].attack, 0);
}

// The capture doctrine spares the last enemy recon (and leaves the jammer off)
// only once no enemy fighter is left; the paper's expert shoots it.
TEST(RulePolicy, CaptureDoctrineSparesRemainingReconOnceNoEnemyFighterIsLeft) {
  RuleParams doctrine;
  doctrine.secure_objective = true;
  for (const bool secure : {false, true}) {
    SmallWorld sw(secure ? doctrine : RuleParams{});
    sw.red(0).x = 300;
    sw.red(0).y = 250;
    sw.red(1).x = 250;
    sw.red(1).y = 250;
    sw.blue(0).x = 700;
    sw.blue(0).y = 400;
    sw.blue(1).x = 400;  // recon, 100 u ahead: in weapon range and cone
    sw.blue(1).y = 250;
    sw.w.step = 1;
    sw.see(1, 400, 250);
    sw.w.tracks[0][1].radar = 3;  // its radar is sensed: worth jamming
    // Blue's fighter still flies: both shoot the recon (the enemy's eyes).
    EXPECT_EQ(sw.act()[0].attack, 2) << "secure=" << secure;
    // Blue's fighter is destroyed.
    sw.blue(0).alive = false;
    sw.w.events.push_back(Event{EventType::Destroyed, 1, 0, -1, 0});
    sw.w.step = 2;
    sw.see(1, 400, 250);
    const std::vector<UavAction> a = sw.act();
    EXPECT_EQ(a[0].attack, secure ? 0 : 2) << "secure=" << secure;
    if (secure) {
      EXPECT_EQ(a[0].jammer, 0);
    }
  }
}

TEST(RulePolicy, HeadingFromTwoConsecutiveObservationsDrivesEvasion) {
  SmallWorld sw;
  // Our recon flies east at (400, 250); an enemy fighter north-east of it
  // approaches westward: (481, 262) then (475, 262). Track::heading is a
  // deliberately wrong 0 so the estimate must come from the two positions.
  sw.red(0).x = 100;
  sw.red(0).y = 100;
  sw.red(1).x = 400;
  sw.red(1).y = 250;
  sw.red(1).heading = 0;
  sw.red(1).speed = 4;
  sw.w.step = 10;
  sw.see(0, 481, 262, 0.0f);
  sw.act();
  sw.w.step = 11;
  sw.see(0, 475, 262, 0.0f);
  const auto a = sw.act();
  const EnemyMemory& m = sw.rule.memory(0);
  EXPECT_NEAR(m.vel.x, -6.0, 1e-4);
  EXPECT_NEAR(m.vel.y, 0.0, 1e-4);
  EXPECT_FALSE(m.vel_from_track);
  // 75 u away now, 57 u in 3 steps: inside its 70 u radar + margin. The recon
  // turns away (south-west, i.e. clockwise: negative roll) at full speed.
  EXPECT_LT(a[1].roll_rate, -0.9f);
  EXPECT_GT(a[1].thrust, 0.0f);
}

TEST(RulePolicy, RadarHopsThroughAPermutationEveryHopPeriod) {
  SmallWorld sw;
  const int K = sw.s.ew.frequencies, P = sw.s.ew.hop_period;
  std::vector<int> seen(size_t(K + 1), 0);
  for (int step = 0; step < K * P; ++step) {
    const int f = sw.rule.radar_frequency(0, step);
    ASSERT_GE(f, 1);
    ASSERT_LE(f, K);
    if (step % P != 0) {
      EXPECT_EQ(f, sw.rule.radar_frequency(0, step - 1));  // constant within a dwell
    } else if (step > 0) {
      EXPECT_NE(f, sw.rule.radar_frequency(0, step - 1));  // hops at the period
    }
    if (step % P == 0) ++seen[size_t(f)];
  }
  for (int f = 1; f <= K; ++f) EXPECT_EQ(seen[size_t(f)], 1) << f;  // a full cycle over K
  // Unit 1 runs the same cycle one hop ahead (team pattern, per-unit phase).
  EXPECT_EQ(sw.rule.radar_frequency(1, 0), sw.rule.radar_frequency(0, P));
}

TEST(RulePolicy, LearnsTheEnemyHopPatternAndSpotJamsIt) {
  const Scenario s = default_scenario();
  Arena arena(s);
  RulePolicy red, blue;
  std::vector<UavAction> actions(size_t(arena.num_uavs()));
  int spot_right = 0, spot_wrong = 0, barrage = 0;
  for (int ep = 0; ep < 5; ++ep) {
    arena.reset(100 + uint64_t(ep));
    red.reset(arena, 0, 7 + uint64_t(ep));
    blue.reset(arena, 1, 8 + uint64_t(ep));
    while (!arena.state().done()) {
      red.act(arena, 0, std::span<UavAction>(actions.data(), 7));
      blue.act(arena, 1, std::span<UavAction>(actions.data() + 7, 7));
      // Red spot jams against the frequencies blue's radars use in this step
      // (units alive at its start; a kill in the step turns a radar off).
      const WorldState& w = arena.state();
      for (int i = 0; i < 5; ++i) {
        const int j = actions[size_t(i)].jammer;
        if (j == 0 || !w.uav(0, i).alive) continue;
        if (j == s.ew.frequencies + 1) {
          ++barrage;
          continue;
        }
        bool match = false;
        for (int e = 0; e < 7; ++e) match = match || (w.uav(1, e).alive && actions[size_t(7 + e)].radar == j);
        match ? ++spot_right : ++spot_wrong;
      }
      arena.step(actions);
    }
    EXPECT_GT(red.frequency_model().total_samples(), 0) << ep;
    // What red learnt is blue's real pattern.
    const int P = s.ew.hop_period;
    int checked = 0;
    for (int h = 0; h < 10; ++h) {
      const int a = blue.radar_frequency(0, h * P), b = blue.radar_frequency(0, (h + 1) * P);
      const FrequencyPrediction pr = red.frequency_model().predict(a, b);
      if (pr.frequency == 0) continue;
      EXPECT_EQ(pr.frequency, blue.radar_frequency(0, (h + 2) * P));
      ++checked;
    }
    EXPECT_GT(checked, 0);
  }
  std::printf("[jam] red fighters: spot right %d, spot wrong %d, barrage %d\n", spot_right,
              spot_wrong, barrage);
  EXPECT_GT(spot_right, 0);
  EXPECT_GT(spot_right, 9 * spot_wrong);  // predictions are nearly always right
}

TEST(RuleBattle, BeatsIdle) {
  const BattleStats st = battle(default_scenario(), "rule", "idle", kEpisodes, 11);
  EXPECT_GE(st.red_wins, kEpisodes * 9 / 10);
  EXPECT_EQ(st.red_failed_attacks, 0);  // hit probability 1: every shot kills
}

TEST(RuleBattle, BeatsRandom) {
  const BattleStats st = battle(default_scenario(), "rule", "random", kEpisodes, 12);
  EXPECT_GE(st.red_wins, kEpisodes * 9 / 10);
  EXPECT_EQ(st.red_failed_attacks, 0);
  // And from the other side of the map.
  const BattleStats sb = battle(default_scenario(), "random", "rule", kEpisodes / 2, 13);
  EXPECT_GE(sb.blue_wins, kEpisodes / 2 * 9 / 10);
}

TEST(RuleBattle, RuleVersusRuleIsRoughlyEven) {
  const BattleStats st = battle(default_scenario(), "rule", "rule", kEpisodes, 14);
  const int decided = st.red_wins + st.blue_wins;
  ASSERT_GT(decided, kEpisodes / 4);
  const double red_share = double(st.red_wins) / decided;
  EXPECT_GE(red_share, 0.40);
  EXPECT_LE(red_share, 0.60);
  EXPECT_EQ(st.red_failed_attacks, 0);
}

// The doctrine changes how red's wins end, and barely whether red wins: until
// red outnumbers blue both fight alike, and once blue's fighters are gone blue
// cannot shoot. The paper's expert never captures; the doctrine mostly does.
TEST(RuleBattle, CaptureDoctrineWinsAboutAsOftenMostlyByCapture) {
  const ScenarioLoad load =
      load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/5v5_rectangle.json");
  ASSERT_TRUE(load.scenario) << "scenarios/5v5_rectangle.json does not load";
  Scenario s = *load.scenario;
  s.max_steps = 1000;
  const BattleStats plain = battle(s, "rule", "rule", kEpisodes, 15);
  const BattleStats capture = battle(s, "rule-capture", "rule", kEpisodes, 15);
  ASSERT_GT(plain.red_wins, kEpisodes / 4);
  EXPECT_EQ(plain.captures, 0);
  EXPECT_GE(capture.red_wins, plain.red_wins - 8);
  EXPECT_GT(capture.captures * 2, capture.red_wins);       // most wins are captures
  EXPECT_GT(capture.mean_length, plain.mean_length + 20);  // holding takes capture_steps
}

}  // namespace
}  // namespace skyisle::sim
