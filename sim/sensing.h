// sim/sensing.h — radar detection geometry (SPEC 2 Sensing). The team picture,
// line of sight (Box2D ray casts), noise and comm delay live in the Arena,
// which owns the Box2D world; this is the per-pair rule they all use.
#pragma once
#include "sim/scenario.h"
#include "sim/world.h"

namespace skyisle::sim {

// Effective radar range of an alive unit with its radar on: the type's range
// times the EW factor (1 when unjammed). 0 when the radar is off or unit dead.
inline double effective_radar_range(const UavState& u, const UavTypeParams& type, double jam) {
  return (u.alive && u.radar != 0) ? type.radar_range * jam : 0.0;
}

// True when `target` lies inside the radar coverage of `radar_unit`: a circle of
// `range` (target distance <= range), limited for fighters to `cone` half-angle
// around the heading when cone < pi (MaCA's fighter radar cone).
bool radar_covers(const UavState& radar_unit, double range, double cone, float tx, float ty);

}  // namespace skyisle::sim
