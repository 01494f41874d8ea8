// tests/sim/test_observation_mirror.cpp — the blue observation is the red one of
// the mirrored world (sim/world/side_frame.h): for a hand-made state S and its mirror
// M (teams swapped, x -> W - x, every heading and bearing psi -> pi - psi, roll
// -> -roll), blue's vector of S equals red's vector of M field by field, and the
// other way round. The state has every block filled (seen tracks, passive
// sensing with bearings off the axes, capture progress), so a dropped or extra
// sign in any field, passive bearings included, shows as a field-named mismatch.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/world/arena.h"
#include "sim/world/observation_writer.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::duel_scenario;

// Blue's S slot `e` is M's red slot `e` and vice versa (team sizes are equal).
UavState mirrored(const UavState& u, double W) {
  UavState m = u;
  m.x = float(W - double(u.x));
  m.heading = float(wrap_angle(kPi - double(u.heading)));
  m.roll = -u.roll;
  m.team = uint8_t(1 - u.team);
  return m;
}

Track mirrored(const Track& t, double W) {
  Track m = t;
  m.x = float(W - double(t.x));
  m.heading = float(wrap_angle(kPi - double(t.heading)));
  m.passive_bearing = float(wrap_angle(kPi - double(t.passive_bearing)));
  return m;
}

WorldState mirror_world(const WorldState& s, double W) {
  WorldState m = s;
  const int n = s.team_size[0];
  for (int t = 0; t < 2; ++t)
    for (int u = 0; u < n; ++u) {
      m.uavs[size_t(m.slot(1 - t, u))] = mirrored(s.uav(t, u), W);
      m.tracks[1 - t][size_t(u)] = mirrored(s.tracks[t][size_t(u)], W);
    }
  if (s.capture_holder >= 0) m.capture_holder = 1 - s.capture_holder;
  return m;
}

// A state with every observation field in use. Positions are multiples of 1/4,
// so W - x is exact in float; headings and bearings avoid 0, pi/2 and pi, where
// a lost sign of cos or sin would go unseen.
WorldState busy_state(const Scenario& s, const WorldState& start) {
  WorldState ws = start;
  const int n = ws.team_size[0];
  const double xs[] = {150.25, 222.5, 261.75, 331.0}, ys[] = {120.5, 301.25, 419.75, 250.0};
  const double hs[] = {0.4, -0.7, 2.5, -2.2}, rolls[] = {0.15, -0.3, 0.05, -0.1};
  for (int t = 0; t < 2; ++t)
    for (int u = 0; u < n; ++u) {
      UavState& x = ws.uavs[size_t(ws.slot(t, u))];
      x.alive = true;
      x.x = float(t == 0 ? xs[u] : 800.0 - xs[(u + 1) % n] + 17.5);
      x.y = float(ys[(u + t) % n]);
      x.heading = float(hs[(u + 2 * t) % n]);
      x.roll = float(rolls[(u + t) % n]);
      x.speed = float(2.5 + 0.5 * u);
      x.hp = float(s.uav(x.type).hit_points * (0.5 + 0.1 * u));
      x.radar = int16_t(1 + (u + t) % 3);
      x.jammer = x.type == UavType::Fighter ? int16_t(u % 3) : int16_t(0);
      x.missiles = int16_t(1 + u);
      x.cooldown = int16_t(u == 1 ? 2 : 0);
    }
  const double bearings[] = {0.9, -2.1, 2.7, -0.35};
  for (int t = 0; t < 2; ++t)
    for (int e = 0; e < n; ++e) {
      Track& tr = ws.tracks[t][size_t(e)];
      const UavState& enemy = ws.uav(1 - t, e);
      tr.seen = (e + t) % 3 != 2;
      tr.x = enemy.x + 3.25f;
      tr.y = enemy.y - 1.5f;
      tr.heading = float(enemy.heading + 0.125);
      tr.radar = enemy.radar;
      tr.passive = true;  // every enemy sensed passively, seen or not
      tr.passive_bearing = float(bearings[(e + 3 * t) % n]);
      tr.passive_unit = int16_t(e % n);
    }
  ws.capture_holder = 0;
  ws.capture_progress = 0.375f;
  return ws;
}

std::vector<float> observe(const Scenario& s, const WorldState& ws, const ObjectiveView& obj, int team,
                           int unit) {
  const ObservationLayout L = make_observation_layout(s, team, ws.uav(team, unit).type);
  std::vector<float> o(size_t(L.size), -99.0f);
  write_observation(s, ws, L, obj, team, unit, o.data());
  return o;
}

TEST(ObservationMirror, BlueViewOfAStateIsRedViewOfTheMirroredState) {
  Scenario s = duel_scenario(3, 1);  // 2 fighters + 1 recon a side
  Arena a(s);
  a.reset(7);
  const double W = s.map_size.x;
  const WorldState S = busy_state(s, a.state());
  const WorldState M = mirror_world(S, W);
  const int n = S.team_size[0];
  const Vec2 centre{371.5, 233.25};
  const std::vector<uint8_t> inside_s = {1, 0, 0, 0, 1, 0}, inside_m = {0, 1, 0, 1, 0, 0};
  const ObjectiveView obj_s{true, centre, inside_s};
  const ObjectiveView obj_m{true, Vec2{W - centre.x, centre.y}, inside_m};
  int passive_checked = 0;
  for (int team = 0; team < 2; ++team)
    for (int u = 0; u < n; ++u) {
      const auto seen_in_s = observe(s, S, obj_s, team, u);
      const auto seen_in_m = observe(s, M, obj_m, 1 - team, u);
      const ObservationLayout L = make_observation_layout(s, team, S.uav(team, u).type);
      ASSERT_EQ(seen_in_s.size(), seen_in_m.size());
      for (size_t i = 0; i < seen_in_s.size(); ++i) {
        EXPECT_NEAR(seen_in_s[i], seen_in_m[i], 2e-5)
            << (team == 1 ? "blue" : "red") << " unit " << u << " field " << L.names[i];
        if (L.names[i].find("passive_bearing") != std::string::npos && std::abs(seen_in_s[i]) > 0.05f)
          ++passive_checked;
      }
    }
  // Every unit's passive bearings were in use and away from zero (not a vacuous match).
  EXPECT_GE(passive_checked, 2 * n * n);
}

TEST(ObservationMirror, PassiveBearingOfBlueIsThePassiveBearingOfTheMirror) {
  // The passive fields one by one, against their definition (observation.cpp
  // index map): the bearing of the sensed radar relative to the own heading,
  // both in the team frame (blue: pi - angle).
  Scenario s = duel_scenario(2, 1);  // a fighter and a recon a side: both enemy strides
  Arena a(s);
  a.reset(3);
  WorldState ws = busy_state(s, a.state());
  const ObjectiveView none{};
  for (int team = 0; team < 2; ++team)
    for (int u = 0; u < ws.team_size[team]; ++u) {
      const ObservationLayout L = make_observation_layout(s, team, ws.uav(team, u).type);
      const auto o = observe(s, ws, none, team, u);
      const double psi = team == 1 ? kPi - ws.uav(team, u).heading : ws.uav(team, u).heading;
      for (int e = 0; e < L.enemy_count; ++e) {
        const Track& t = ws.tracks[team][size_t(e)];
        const double b = team == 1 ? kPi - t.passive_bearing : t.passive_bearing;
        const std::string p = "enemy[" + std::to_string(e) + "].";
        auto at = [&](const std::string& f) {
          for (size_t i = 0; i < L.names.size(); ++i)
            if (L.names[i] == p + f) return o[i];
          ADD_FAILURE() << "no field " << p + f;
          return 0.0f;
        };
        EXPECT_EQ(at("passive"), 1.0f);
        EXPECT_NEAR(at("cos_passive_bearing"), std::cos(b - psi), 1e-5) << "team " << team << " " << p;
        EXPECT_NEAR(at("sin_passive_bearing"), std::sin(b - psi), 1e-5) << "team " << team << " " << p;
      }
    }
}

}  // namespace
}  // namespace skyisle::sim
