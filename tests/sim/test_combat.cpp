// tests/sim/test_combat.cpp — attack validity (each reason), hit chance, missiles,
// cooldown, simultaneous resolution and missile delay (paper Table 4).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/combat.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::count_events;
using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;

struct Pair {
  UavState a, t;
  Track tr;
  CombatParams c;
  Pair() {
    a.alive = true;
    a.type = UavType::Fighter;
    a.missiles = 4;
    t.alive = true;
    t.x = 100;
    tr.seen = true;
  }
  AttackCheck check(int attack = 1) const { return check_attack(a, attack, 2, &t, &tr, c); }
};

TEST(Combat, EachInvalidReason) {
  Pair p;
  EXPECT_EQ(p.check(), AttackCheck::Valid);
  EXPECT_EQ(p.check(0), AttackCheck::None);
  EXPECT_EQ(check_attack(p.a, 3, 2, nullptr, nullptr, p.c), AttackCheck::BadSlot);
  { Pair q; q.t.alive = false; EXPECT_EQ(q.check(), AttackCheck::TargetDead); }
  { Pair q; q.tr.seen = false; EXPECT_EQ(q.check(), AttackCheck::NotInPicture); }
  { Pair q; q.t.x = 150.5f; EXPECT_EQ(q.check(), AttackCheck::OutOfRange); }
  { Pair q; q.t.x = 150.0f; EXPECT_EQ(q.check(), AttackCheck::Valid); }
  { Pair q; q.c.attack_cone = 1.0; q.t.x = -100; EXPECT_EQ(q.check(), AttackCheck::OutOfCone); }
  { Pair q; q.c.attack_cone = 1.0; q.t.x = 100; q.t.y = 100; EXPECT_EQ(q.check(), AttackCheck::Valid); }
  { Pair q; q.a.missiles = 0; EXPECT_EQ(q.check(), AttackCheck::NoMissiles); }
  { Pair q; q.a.cooldown = 1; EXPECT_EQ(q.check(), AttackCheck::Cooldown); }
  { Pair q; q.a.type = UavType::Recon; EXPECT_EQ(q.check(), AttackCheck::None); }
  { Pair q; q.a.alive = false; EXPECT_EQ(q.check(), AttackCheck::None); }
}

TEST(Combat, HitChanceFalloffWithAimBias) {
  CombatParams c;
  EXPECT_DOUBLE_EQ(hit_chance(140.0, c), 1.0);  // paper: attack percent 1, bias 1
  c.aim_bias = 2.0;
  EXPECT_NEAR(hit_chance(75.0, c), std::exp(-0.5), 1e-12);  // 0.6065
  c.hit_probability = 0.5;
  EXPECT_NEAR(hit_chance(0.0, c), 0.5, 1e-12);
}

// Red fighter 0 and blue fighter 0 fly side by side 50 u apart; red recon
// detects so both teams... only red sees unless blue's radar is on.
struct Duel {
  Arena a;
  std::vector<UavAction> acts;
  explicit Duel(const Scenario& s) : a(s) {
    a.reset(3);
    park_all(a);
    a.place_uav(0, 0, {100, 200}, 0.0, 4.0);
    a.place_uav(1, 0, {100, 250}, 0.0, 4.0);
    acts = idle_actions(a);
  }
  UavAction& red() { return acts[0]; }
  UavAction& blue() { return acts[size_t(a.state().slot(1, 0))]; }
};

TEST(Combat, ValidAttackKillsConsumesMissileAndCoolsDown) {
  Scenario s = duel_scenario();
  s.combat.damage = 50;  // two hits to kill 100 hp
  Duel d(s);
  d.red().radar = 1;
  d.a.step(d.acts);  // detect first: the picture validates the attack
  ASSERT_TRUE(d.a.state().tracks[0][0].seen);
  d.red().attack = 1;
  d.a.step(d.acts);
  const WorldState& ws = d.a.state();
  EXPECT_EQ(count_events(ws, EventType::Shot), 1);
  EXPECT_EQ(count_events(ws, EventType::Hit), 1);
  EXPECT_FLOAT_EQ(ws.uav(1, 0).hp, 50.0f);
  EXPECT_EQ(ws.uav(0, 0).missiles, 3);
  EXPECT_EQ(ws.uav(0, 0).cooldown, 5);
  // Cooldown: the next 4 steps are invalid attacks (reason Cooldown), the 5th fires.
  for (int k = 1; k <= 4; ++k) {
    d.a.step(d.acts);
    ASSERT_EQ(count_events(ws, EventType::InvalidAttack), 1) << k;
    EXPECT_FLOAT_EQ(ws.events[0].value, float(int(AttackCheck::Cooldown)));
    EXPECT_FLOAT_EQ(ws.reward[0], -1.0f);  // failed attack (paper Table 1)
  }
  d.a.step(d.acts);
  EXPECT_EQ(count_events(ws, EventType::Kill), 1);
  EXPECT_EQ(count_events(ws, EventType::Destroyed), 1);
  EXPECT_FALSE(ws.uav(1, 0).alive);
  EXPECT_EQ(ws.uav(1, 0).death_step, ws.step);
  EXPECT_FLOAT_EQ(ws.reward[0], 1.0f);                          // kill +1
  EXPECT_FLOAT_EQ(ws.reward[size_t(ws.slot(1, 0))], -14.0f);  // destroyed -14
  EXPECT_EQ(d.a.metrics(0).kills, 1);
  EXPECT_EQ(d.a.metrics(0).shots, 2);
  EXPECT_EQ(d.a.metrics(0).hits, 2);
  EXPECT_EQ(d.a.metrics(0).failed_attacks, 4);
  EXPECT_EQ(d.a.metrics(1).losses, 1);
  // A dead target is an invalid attack.
  d.a.step(d.acts);
  ASSERT_EQ(count_events(ws, EventType::InvalidAttack), 1);
}

TEST(Combat, AttackWithoutPictureIsInvalid) {
  Scenario s = duel_scenario();
  Duel d(s);
  d.red().attack = 1;  // radar off: not in the picture
  d.a.step(d.acts);
  ASSERT_EQ(count_events(d.a.state(), EventType::InvalidAttack), 1);
  EXPECT_FLOAT_EQ(d.a.state().events[0].value, float(int(AttackCheck::NotInPicture)));
  EXPECT_EQ(d.a.state().uav(0, 0).missiles, 4);
}

TEST(Combat, BothSidesFireSimultaneously) {
  Scenario s = duel_scenario();
  Duel d(s);
  d.red().radar = 1;
  d.blue().radar = 1;
  d.a.step(d.acts);
  d.red().attack = 1;
  d.blue().attack = 1;
  d.a.step(d.acts);
  // Red's slot comes first, yet blue's shot still flies: both die.
  EXPECT_FALSE(d.a.state().uav(0, 0).alive);
  EXPECT_FALSE(d.a.state().uav(1, 0).alive);
  EXPECT_EQ(count_events(d.a.state(), EventType::Kill), 2);
}

TEST(Combat, MissileDelayResolvesLater) {
  Scenario s = duel_scenario();
  s.combat.missile_delay_steps = 3;
  Duel d(s);
  d.red().radar = 1;
  d.a.step(d.acts);
  d.red().attack = 1;
  d.a.step(d.acts);
  const int fired = d.a.state().step;
  EXPECT_EQ(count_events(d.a.state(), EventType::Shot), 1);
  EXPECT_EQ(count_events(d.a.state(), EventType::Hit), 0);
  d.red().attack = 0;
  while (d.a.state().step < fired + 3) {
    EXPECT_TRUE(d.a.state().uav(1, 0).alive);
    d.a.step(d.acts);
  }
  EXPECT_EQ(count_events(d.a.state(), EventType::Hit), 1);
  EXPECT_FALSE(d.a.state().uav(1, 0).alive);
}

TEST(Combat, HitProbabilityIsDrawnFromTheArenaRng) {
  Scenario s = duel_scenario();
  s.combat.hit_probability = 0.3;
  s.combat.cooldown_steps = 0;
  s.combat.missiles = 1000;  // the upper end of its range: one per shot below
  s.combat.damage = 0.001;  // never kill: count hits
  Duel d(s);
  d.red().radar = 1;
  d.a.step(d.acts);
  d.red().attack = 1;
  for (int i = 0; i < 1000; ++i) {
    d.a.place_uav(0, 0, {100, 200}, 0.0);
    d.a.place_uav(1, 0, {100, 250}, 0.0);
    d.a.step(d.acts);
  }
  const auto m = d.a.metrics(0);
  EXPECT_EQ(m.shots, 1000);
  EXPECT_NEAR(m.hits / 1000.0, 0.3, 0.05);
  EXPECT_EQ(m.failed_attacks, 1000 - m.hits);  // misses are failed attacks
}

}  // namespace
}  // namespace skyisle::sim
