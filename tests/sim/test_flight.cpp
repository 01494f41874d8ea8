// tests/sim/test_flight.cpp — bank-to-turn model (paper 3.2), pure and through Box2D.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/flight.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

// Radius of the circle through three points.
double circumradius(Vec2 a, Vec2 b, Vec2 c) {
  const double ab = length(b - a), bc = length(c - b), ca = length(a - c);
  const double area2 = std::abs(cross(b - a, c - a));
  return ab * bc * ca / (2.0 * area2);
}

TEST(Flight, RollIntegratesAndClampsAtThirtyDegrees) {
  Scenario s;
  UavState u;
  u.speed = 4.0f;
  advance_flight(u, 1.0f, 0.0f, s.fighter, s.flight);
  EXPECT_NEAR(u.roll, deg_to_rad(15.0), 1e-6);
  for (int i = 0; i < 10; ++i) advance_flight(u, 1.0f, 0.0f, s.fighter, s.flight);
  EXPECT_NEAR(u.roll, deg_to_rad(30.0), 1e-6);
  for (int i = 0; i < 10; ++i) advance_flight(u, -1.0f, 0.0f, s.fighter, s.flight);
  EXPECT_NEAR(u.roll, -deg_to_rad(30.0), 1e-6);
  // Commands beyond [-1, 1] are clamped, not amplified.
  UavState v;
  v.speed = 4.0f;
  advance_flight(v, 5.0f, 0.0f, s.fighter, s.flight);
  EXPECT_NEAR(v.roll, deg_to_rad(15.0), 1e-6);
}

TEST(Flight, HeadingRateFollowsTanRollNormalisedToMaxTurn) {
  Scenario s;
  UavState u;
  u.speed = 6.0f;
  advance_flight(u, 1.0f, 0.0f, s.fighter, s.flight);  // roll 15 deg
  const double expected = 0.26 * std::tan(deg_to_rad(15.0)) / std::tan(deg_to_rad(30.0));
  EXPECT_NEAR(u.heading, expected, 1e-6);              // 0.1206 rad
  const float h0 = u.heading;
  advance_flight(u, 1.0f, 0.0f, s.fighter, s.flight);  // roll 30 deg: full max_turn
  EXPECT_NEAR(u.heading - h0, 0.26, 1e-6);
  // Independent of speed: the same at the slowest speed.
  UavState slow;
  slow.speed = 2.0f;
  slow.roll = float(deg_to_rad(30.0));
  advance_flight(slow, 0.0f, -1.0f, s.fighter, s.flight);
  EXPECT_NEAR(slow.heading, 0.26, 1e-6);
}

TEST(Flight, SpeedStaysBetweenMinAndMax) {
  Scenario s;
  UavState u;
  u.speed = 4.0f;
  advance_flight(u, 0.0f, 1.0f, s.fighter, s.flight);
  EXPECT_FLOAT_EQ(u.speed, 4.5f);
  for (int i = 0; i < 20; ++i) advance_flight(u, 0.0f, 1.0f, s.fighter, s.flight);
  EXPECT_FLOAT_EQ(u.speed, 6.0f);
  for (int i = 0; i < 20; ++i) advance_flight(u, 0.0f, -1.0f, s.fighter, s.flight);
  EXPECT_FLOAT_EQ(u.speed, 2.0f);
  const Vec2 v = advance_flight(u, 0.0f, 0.0f, s.fighter, s.flight);
  EXPECT_NEAR(length(v), 2.0, 1e-9);
}

TEST(Flight, FullBankTurnRadiusIsSpeedOverMaxTurn) {
  Scenario s;
  UavState u;
  u.speed = 6.0f;
  u.roll = float(s.flight.max_roll);
  Vec2 p{0, 0};
  std::vector<Vec2> pts;
  for (int i = 0; i < 30; ++i) {
    const Vec2 v = advance_flight(u, 1.0f, 0.0f, s.fighter, s.flight);
    p = p + v;
    pts.push_back(p);
  }
  const double r = circumradius(pts[5], pts[10], pts[15]);
  const double expected = full_bank_turn_radius(6.0, 0.26);  // 23.08 u
  EXPECT_NEAR(r, expected, 0.01 * expected);
}

TEST(Flight, ArenaBodyFollowsTheFlightModelThroughBox2d) {
  Scenario s = testing::duel_scenario();
  s.ew.enabled = false;
  Arena a(s);
  a.reset(1);
  testing::park_all(a);
  a.place_uav(0, 0, {200, 250}, 0.0, 4.0);
  auto acts = testing::idle_actions(a);
  acts[0].roll_rate = 1.0f;
  std::vector<Vec2> pts;
  for (int i = 0; i < 20; ++i) {
    a.step(acts);
    pts.push_back({a.state().uav(0, 0).x, a.state().uav(0, 0).y});
  }
  const double r = circumradius(pts[4], pts[9], pts[14]);
  const double expected = 4.0 / 0.26;  // 15.38 u at mid speed
  EXPECT_NEAR(r, expected, 0.01 * expected);
  // A straight leg at 4 u/step moves exactly 4 u per step.
  a.place_uav(0, 0, {200, 250}, 0.0, 4.0);
  acts[0].roll_rate = -1.0f;
  for (int i = 0; i < 2; ++i) a.step(acts);  // roll back to 0
  const float x0 = a.state().uav(0, 0).x, y0 = a.state().uav(0, 0).y;
  acts[0].roll_rate = 0.0f;
  a.step(acts);
  const auto& u = a.state().uav(0, 0);
  EXPECT_NEAR(u.roll, 0.0, 1e-6);
  EXPECT_NEAR(std::hypot(u.x - x0, u.y - y0), 4.0, 1e-3);
}

}  // namespace
}  // namespace skyisle::sim
