// tests/sim/test_ew.cpp — electronic warfare: spot / barrage range reduction,
// frequency and sector rules, Jam events, passive bearing sensing.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/electronic_warfare.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::count_events;
using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;

UavState unit(float x, float y, float heading, UavType type = UavType::Fighter) {
  UavState u;
  u.alive = true;
  u.type = type;
  u.x = x;
  u.y = y;
  u.heading = heading;
  return u;
}

TEST(ElectronicWarfare, SpotOnFrequencyBarrageAndMisses) {
  EwParams ew;  // K 10, jam range 120, sector 30 deg, spot 0.4, barrage 0.7
  UavState jammer = unit(0, 0, 0);
  UavState radar = unit(100, 0, kPi);
  radar.radar = 4;
  const double base = 70.0;
  jammer.jammer = 4;  // spot on the radar's frequency
  EXPECT_NEAR(base * jam_factor(jammer, radar, ew), 28.0, 1e-9);
  jammer.jammer = 11;  // barrage (K + 1)
  EXPECT_NEAR(base * jam_factor(jammer, radar, ew), 49.0, 1e-9);
  jammer.jammer = 5;  // spot on another frequency
  EXPECT_DOUBLE_EQ(jam_factor(jammer, radar, ew), 1.0);
  jammer.jammer = 4;
  jammer.heading = float(kPi / 2);  // radar 90 deg outside the 30 deg sector
  EXPECT_DOUBLE_EQ(jam_factor(jammer, radar, ew), 1.0);
  jammer.heading = float(deg_to_rad(29.0));  // just inside the sector
  EXPECT_DOUBLE_EQ(jam_factor(jammer, radar, ew), 0.4);
  jammer.heading = 0;
  radar.x = 121;  // beyond jam_range 120
  EXPECT_DOUBLE_EQ(jam_factor(jammer, radar, ew), 1.0);
  radar.x = 100;
  jammer.jammer = 0;
  EXPECT_DOUBLE_EQ(jam_factor(jammer, radar, ew), 1.0);
  jammer.jammer = 4;
  ew.enabled = false;
  EXPECT_DOUBLE_EQ(jam_factor(jammer, radar, ew), 1.0);
}

TEST(ElectronicWarfare, JammedRadarRangeInTheArena) {
  Scenario s = duel_scenario();
  Arena a(s);
  struct Case {
    int jammer;
    float range;
  } cases[] = {{4, 28.0f}, {11, 49.0f}, {5, 70.0f}, {0, 70.0f}};
  for (const Case& c : cases) {
    a.reset(1);
    park_all(a);
    // Blue fighter 0 jams towards +x; the red fighter 100 u ahead, both flying +x.
    a.place_uav(1, 0, {100, 250}, 0.0, 4.0);
    a.place_uav(0, 0, {200, 250}, 0.0, 4.0);
    auto acts = idle_actions(a);
    acts[0].radar = 4;
    acts[size_t(a.state().slot(1, 0))].jammer = int16_t(c.jammer);
    a.step(acts);
    EXPECT_FLOAT_EQ(a.state().uav(0, 0).radar_range, c.range) << "jammer " << c.jammer;
    EXPECT_EQ(count_events(a.state(), EventType::Jam, 1), c.range < 70.0f ? 1 : 0);
  }
}

TEST(ElectronicWarfare, SpotJammingShrinksDetection) {
  Scenario s = duel_scenario();
  Arena a(s);
  auto acts = idle_actions(a);
  acts[0].radar = 2;
  const int blue_f = a.state().slot(1, 0);
  acts[size_t(blue_f)].jammer = 2;
  for (double gap : {27.0, 29.0}) {
    a.reset(1);
    park_all(a);
    // The jammer is behind the red fighter, pointing at it; the radar's range is
    // 28 under spot jamming, so the jammer 27 u away is seen, 29 u is not.
    a.place_uav(1, 0, {200 - gap, 250}, 0.0, 4.0);
    a.place_uav(0, 0, {200, 250}, 0.0, 4.0);
    a.step(acts);
    EXPECT_EQ(a.state().tracks[0][0].seen, gap < 28.0) << gap;
  }
}

TEST(ElectronicWarfare, PassiveReceiversSenseBearingAndFrequency) {
  EwParams ew;
  UavState rx = unit(0, 0, 0);
  UavState em = unit(0, 150, 0);
  em.radar = 7;
  EXPECT_TRUE(passive_senses(rx, em, ew));
  em.y = 201;  // beyond passive_range 200
  EXPECT_FALSE(passive_senses(rx, em, ew));
  em.y = 150;
  em.radar = 0;  // silent radar
  EXPECT_FALSE(passive_senses(rx, em, ew));
  em.radar = 7;
  rx.type = UavType::Recon;  // only fighters carry receivers
  EXPECT_FALSE(passive_senses(rx, em, ew));

  Scenario s = duel_scenario();
  Arena a(s);
  a.reset(1);
  park_all(a);
  a.place_uav(0, 0, {100, 100}, 0.0, 4.0);
  a.place_uav(1, 0, {100, 250}, 0.0, 4.0);  // 150 u due north, out of radar range
  auto acts = idle_actions(a);
  acts[size_t(a.state().slot(1, 0))].radar = 7;
  a.step(acts);
  const Track& t = a.state().tracks[0][0];
  EXPECT_FALSE(t.seen);
  EXPECT_TRUE(t.passive);
  EXPECT_EQ(t.radar, 7);
  EXPECT_EQ(t.passive_unit, 0);
  EXPECT_NEAR(t.passive_bearing, kPi / 2, 1e-4);
}

}  // namespace
}  // namespace skyisle::sim
