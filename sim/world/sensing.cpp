// sim/world/sensing.cpp — see sensing.h.
#include "sim/world/sensing.h"

#include <algorithm>
#include <cmath>

#include "sim/world/electronic_warfare.h"

namespace skyisle::sim {

bool radar_covers(const UavState& radar_unit, double range, double cone, float tx, float ty) {
  if (range <= 0.0) return false;
  const double dx = double(tx) - radar_unit.x;
  const double dy = double(ty) - radar_unit.y;
  const double d2 = dx * dx + dy * dy;
  if (d2 > range * range) return false;
  if (radar_unit.type == UavType::Fighter && cone < kPi && d2 > 0.0) {
    const double off = wrap_angle(std::atan2(dy, dx) - double(radar_unit.heading));
    if (std::abs(off) > cone) return false;
  }
  return true;
}

void refresh_track(Track& tr, const UavState& en, double position_noise, int step, Rng& rng) {
  tr.x = en.x;
  tr.y = en.y;
  tr.heading = en.heading;
  if (position_noise > 0.0) {
    tr.x += float(position_noise) * rng.normal();
    tr.y += float(position_noise) * rng.normal();
  }
  tr.last_seen_step = int16_t(std::min(step, 32767));
}

void sense_passive(const WorldState& ws, int team, const UavState& en, const EwParams& ew,
                   double bearing_noise, Rng& rng, Track& tr) {
  if (!ew.enabled || !en.alive || en.radar == 0) return;
  double best = -1.0;
  int best_u = -1;
  for (int u = 0; u < ws.team_size[team]; ++u) {
    const UavState& rx = ws.uav(team, u);
    if (!passive_senses(rx, en, ew)) continue;
    const double d2 = (double(en.x) - rx.x) * (double(en.x) - rx.x) +
                      (double(en.y) - rx.y) * (double(en.y) - rx.y);
    if (best_u < 0 || d2 < best) {
      best = d2;
      best_u = u;
    }
  }
  if (best_u < 0) return;
  const UavState& rx = ws.uav(team, best_u);
  double b = std::atan2(double(en.y) - rx.y, double(en.x) - rx.x);
  if (bearing_noise > 0.0) b += bearing_noise * rng.normal();
  tr.passive = true;
  tr.passive_bearing = float(wrap_angle(b));
  tr.passive_unit = int16_t(best_u);
  tr.radar = en.radar;
}

}  // namespace skyisle::sim
