// sim/policy/steering.cpp — heading/speed controller and avoidance fields (see steering.h).
#include "sim/policy/steering.h"

#include <algorithm>
#include <cmath>

namespace skyisle::sim {

SteeringLimits steering_limits(const Scenario& s, UavType type) {
  const UavTypeParams& t = s.uav(type);
  SteeringLimits l;
  l.max_turn = t.max_turn;
  l.max_roll = s.flight.max_roll;
  l.max_roll_rate = s.flight.max_roll_rate;
  l.max_accel = s.flight.max_accel;
  l.min_speed = t.min_speed;
  l.max_speed = t.max_speed;
  return l;
}

void steer(const UavState& u, double desired_heading, double desired_speed,
           const SteeringLimits& lim, UavAction& out) {
  const double err = wrap_angle(desired_heading - double(u.heading));
  // flight.h: psi' = psi + max_turn tan(phi') / tan(max_roll), phi' = phi + r max_roll_rate.
  const double rate = std::clamp(0.5 * err, -lim.max_turn, lim.max_turn);
  const double tan_max = std::tan(lim.max_roll);
  const double bank = std::atan(rate / std::max(lim.max_turn, 1e-9) * tan_max);
  const double roll_cmd = lim.max_roll_rate > 0 ? (bank - double(u.roll)) / lim.max_roll_rate : 0.0;
  out.roll_rate = float(std::clamp(roll_cmd, -1.0, 1.0));
  const double v = std::clamp(desired_speed, lim.min_speed, lim.max_speed);
  const double thrust = lim.max_accel > 0 ? (v - double(u.speed)) / lim.max_accel : 0.0;
  out.thrust = float(std::clamp(thrust, -1.0, 1.0));
}

Vec2 edge_repulsion(Vec2 pos, Vec2 map_size, double margin) {
  Vec2 r{0, 0};
  if (margin <= 0) return r;
  auto push = [margin](double d) { return d < margin ? (margin - std::max(d, 0.0)) / margin : 0.0; };
  r.x += push(pos.x) - push(map_size.x - pos.x);
  r.y += push(pos.y) - push(map_size.y - pos.y);
  return r;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b, Vec2* nearest) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 q = a + ab * t;
  if (nearest) *nearest = q;
  return length(p - q);
}

Vec2 terrain_repulsion(Vec2 pos, std::span<const Polygon> solids, double margin) {
  Vec2 r{0, 0};
  for (const Polygon& poly : solids) {
    const size_t n = poly.size();
    if (n < 3) continue;
    double best = 1e300;
    Vec2 bestq{};
    for (size_t i = 0; i < n; ++i) {
      Vec2 q;
      const double d = distance_to_segment(pos, poly[i], poly[(i + 1) % n], &q);
      if (d < best) {
        best = d;
        bestq = q;
      }
    }
    const bool inside = point_in_polygon(poly, pos);
    if (!inside && best >= margin) continue;
    Vec2 away = pos - bestq;
    const double len = length(away);
    if (len < 1e-9) continue;
    away = away * (1.0 / len);
    if (inside) away = away * -1.0;  // nearest boundary point lies outward
    const double w = inside ? 2.0 : (margin - best) / margin;
    r = r + away * w;
  }
  return r;
}

}  // namespace skyisle::sim
