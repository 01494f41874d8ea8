// tests/sim/test_sensing.cpp — radar ranges, team picture, Detect events, cone,
// line of sight, comm delay and noise (paper Table 4).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/sensing.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::count_events;
using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;

// Red unit `ru` and blue fighter 0 fly side by side along +x at the same speed,
// `gap` units apart in y, so their distance after the step is still `gap`.
void side_by_side(Arena& a, int ru, double gap) {
  park_all(a);
  a.place_uav(0, ru, {100, 200}, 0.0, 4.0);
  a.place_uav(1, 0, {100, 200 + gap}, 0.0, 4.0);
}

TEST(Sensing, RadarCoversIsACircleOfTheRange) {
  UavState r;
  r.alive = true;
  r.type = UavType::Recon;
  r.x = 100;
  r.y = 100;
  EXPECT_TRUE(radar_covers(r, 70.0, kPi, 170.0f, 100.0f));
  EXPECT_FALSE(radar_covers(r, 70.0, kPi, 170.1f, 100.0f));
  EXPECT_TRUE(radar_covers(r, 70.0, kPi, 100.0f, 30.0f));
  EXPECT_FALSE(radar_covers(r, 0.0, kPi, 100.0f, 100.0f));
}

TEST(Sensing, FighterRadarRangeIs70) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  Arena a(s);
  auto acts = idle_actions(a);
  acts[0].radar = 1;  // red fighter
  for (double gap : {69.0, 71.0}) {
    a.reset(1);
    side_by_side(a, 0, gap);
    a.step(acts);
    EXPECT_FLOAT_EQ(a.state().uav(0, 0).radar_range, 70.0f);
    EXPECT_EQ(a.state().tracks[0][0].seen, gap < 70.0) << "gap " << gap;
    EXPECT_EQ(count_events(a.state(), EventType::Detect, 0), gap < 70.0 ? 1 : 0);
  }
}

TEST(Sensing, ReconRadarRangeIs100AndThePictureIsShared) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  Arena a(s);
  auto acts = idle_actions(a);
  acts[1].radar = 3;  // red recon (slot 1)
  for (double gap : {99.0, 101.0}) {
    a.reset(1);
    side_by_side(a, 1, gap);
    a.step(acts);
    EXPECT_FLOAT_EQ(a.state().uav(0, 1).radar_range, 100.0f);
    // The recon's detection is in the team picture the fighter uses too.
    EXPECT_EQ(a.state().tracks[0][0].seen, gap < 100.0) << "gap " << gap;
  }
}

TEST(Sensing, DetectEventOnlyWhenTheEnemyNewlyEntersTheRadar) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  Arena a(s);
  a.reset(1);
  side_by_side(a, 1, 50.0);
  auto acts = idle_actions(a);
  acts[1].radar = 1;
  a.step(acts);
  EXPECT_EQ(count_events(a.state(), EventType::Detect), 1);
  EXPECT_FLOAT_EQ(a.state().reward[1], 1.0f);  // +detect (paper Table 1)
  a.step(acts);
  EXPECT_EQ(count_events(a.state(), EventType::Detect), 0);
  EXPECT_TRUE(a.state().tracks[0][0].seen);
  acts[1].radar = 0;  // off: lost from the picture
  a.step(acts);
  EXPECT_FALSE(a.state().tracks[0][0].seen);
  acts[1].radar = 1;  // on again: a new detection
  a.step(acts);
  EXPECT_EQ(count_events(a.state(), EventType::Detect), 1);
  EXPECT_EQ(a.metrics(0).detections, 2);
}

TEST(Sensing, TracksHoldThePositionSeenNotLaterTruth) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  Arena a(s);
  a.reset(1);
  side_by_side(a, 1, 50.0);
  auto acts = idle_actions(a);
  acts[1].radar = 1;
  a.step(acts);
  const Track t = a.state().tracks[0][0];
  EXPECT_NEAR(t.x, a.state().uav(1, 0).x, 1e-4);
  EXPECT_EQ(t.last_seen_step, 1);
  acts[1].radar = 0;
  a.step(acts);
  EXPECT_FLOAT_EQ(a.state().tracks[0][0].x, t.x);  // last known, not the new truth
  EXPECT_NE(a.state().uav(1, 0).x, t.x);
}

TEST(Sensing, FighterConeLimitsDetectionWhenNarrow) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  s.sensing.fighter_radar_cone = 0.5;  // rad half-angle
  Arena a(s);
  auto acts = idle_actions(a);
  acts[0].radar = 1;
  a.reset(1);
  side_by_side(a, 0, 50.0);  // enemy at 90 deg off the nose
  a.step(acts);
  EXPECT_FALSE(a.state().tracks[0][0].seen);
  a.reset(1);
  park_all(a);
  a.place_uav(0, 0, {100, 200}, 0.0, 4.0);
  a.place_uav(1, 0, {150, 210}, 0.0, 4.0);  // about 0.2 rad off the nose
  a.step(acts);
  EXPECT_TRUE(a.state().tracks[0][0].seen);
}

TEST(Sensing, SolidBlocksSightIslandCutsLineOfSight) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  Island wall;
  wall.shape = IslandShape::Rectangle;
  wall.center = {150, 100};
  wall.size = {20, 30};
  wall.solid = true;
  wall.blocks_sight = true;
  s.islands.push_back(wall);
  for (bool los : {true, false}) {
    s.sensing.line_of_sight = los;
    Arena a(s);
    a.reset(1);
    park_all(a);
    // Both fly +y, on either side of the wall: the sight line crosses it.
    a.place_uav(0, 1, {110, 90}, kPi / 2, 4.0);
    a.place_uav(1, 0, {190, 90}, kPi / 2, 4.0);
    auto acts = idle_actions(a);
    acts[1].radar = 1;
    a.step(acts);
    EXPECT_EQ(a.state().tracks[0][0].seen, !los) << "line_of_sight " << los;
    EXPECT_TRUE(a.state().uav(0, 1).alive);
  }
}

TEST(Sensing, CommDelayPublishesThePictureKStepsLate) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  s.sensing.comm_delay_steps = 2;
  Arena a(s);
  a.reset(1);
  side_by_side(a, 1, 50.0);
  auto acts = idle_actions(a);
  acts[1].radar = 1;
  a.step(acts);
  EXPECT_EQ(count_events(a.state(), EventType::Detect), 1);  // the radar sees it now
  EXPECT_FALSE(a.state().tracks[0][0].seen);                 // the team learns later
  a.step(acts);
  EXPECT_FALSE(a.state().tracks[0][0].seen);
  a.step(acts);
  EXPECT_TRUE(a.state().tracks[0][0].seen);
  EXPECT_EQ(a.state().tracks[0][0].last_seen_step, 1);
}

TEST(Sensing, PositionNoiseHasTheConfiguredSpread) {
  Scenario s = duel_scenario();
  s.ew.enabled = false;
  s.sensing.position_noise = 5.0;
  Arena a(s);
  a.reset(7);
  auto acts = idle_actions(a);
  acts[1].radar = 1;
  double sum2 = 0;
  int n = 0;
  for (int i = 0; i < 400; ++i) {
    side_by_side(a, 1, 50.0);
    a.step(acts);
    const Track& t = a.state().tracks[0][0];
    ASSERT_TRUE(t.seen);
    const double dx = t.x - a.state().uav(1, 0).x;
    sum2 += dx * dx;
    ++n;
  }
  const double sd = std::sqrt(sum2 / n);
  EXPECT_NEAR(sd, 5.0, 0.6);
}

}  // namespace
}  // namespace skyisle::sim
