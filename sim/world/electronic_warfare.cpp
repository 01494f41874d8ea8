// sim/world/electronic_warfare.cpp — jamming geometry and passive sensing; rules in the header.
#include "sim/world/electronic_warfare.h"

#include <cmath>

namespace skyisle::sim {

double jam_factor(const UavState& jammer, const UavState& radar_unit, const EwParams& ew) {
  return jam_factor(jammer, std::cos(double(jammer.heading)), std::sin(double(jammer.heading)),
                    radar_unit, ew);
}

double jam_factor(const UavState& jammer, double ch, double sh, const UavState& radar_unit,
                  const EwParams& ew) {
  if (!ew.enabled || !jammer.alive || !radar_unit.alive || radar_unit.radar == 0) return 1.0;
  if (jammer.type != UavType::Fighter || jammer.jammer == 0) return 1.0;
  const bool barrage = jammer_is_barrage(jammer.jammer, ew.frequencies);
  const bool spot_hit = jammer_is_spot(jammer.jammer, ew.frequencies) &&
                        jammer.jammer == radar_unit.radar;
  if (!barrage && !spot_hit) return 1.0;  // spot jamming on another frequency does nothing
  const double dx = double(radar_unit.x) - jammer.x;
  const double dy = double(radar_unit.y) - jammer.y;
  const double d2 = dx * dx + dy * dy;
  if (d2 > ew.jam_range * ew.jam_range) return 1.0;
  if (ew.jam_sector < kPi && d2 > 0.0) {
    // |angle off the jammer's heading| <= sector  <=>  cos(off) >= cos(sector).
    if (dx * ch + dy * sh < std::cos(ew.jam_sector) * std::sqrt(d2)) return 1.0;
  }
  return barrage ? ew.barrage_factor : ew.spot_factor;
}

void strongest_jammers(const WorldState& ws, const double* cos_h, const double* sin_h,
                       const EwParams& ew, float* jam, int16_t* jam_by) {
  // All pairs: jammers are few and the test is a few multiplies.
  const int n = int(ws.uavs.size());
  for (int r = 0; r < n; ++r) {
    const UavState& ru = ws.uavs[size_t(r)];
    float best = 1.0f;
    int16_t by = -1;
    if (ew.enabled && ru.alive && ru.radar != 0) {
      const int et = r < ws.team_size[0] ? 1 : 0;
      for (int j = 0; j < ws.team_size[et]; ++j) {
        const int js = ws.slot(et, j);
        const UavState& jm = ws.uavs[size_t(js)];
        if (!jm.alive || jm.jammer == 0) continue;
        const double f = jam_factor(jm, cos_h[js], sin_h[js], ru, ew);
        if (f < best) {
          best = float(f);
          by = int16_t(js);
        }
      }
    }
    jam[r] = best;
    jam_by[r] = by;
  }
}

bool passive_senses(const UavState& receiver, const UavState& emitter, const EwParams& ew) {
  if (!ew.enabled || !receiver.alive || !emitter.alive || emitter.radar == 0) return false;
  if (receiver.type != UavType::Fighter) return false;
  const double dx = double(emitter.x) - receiver.x;
  const double dy = double(emitter.y) - receiver.y;
  return dx * dx + dy * dy <= ew.passive_range * ew.passive_range;
}

}  // namespace skyisle::sim
