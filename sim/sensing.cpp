// sim/sensing.cpp — see sensing.h.
#include "sim/sensing.h"

#include <cmath>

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

}  // namespace skyisle::sim
