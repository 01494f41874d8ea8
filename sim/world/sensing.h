// sim/world/sensing.h — radar detection geometry (paper Table 4 ranges). The team picture,
// line of sight (Box2D ray casts), noise and comm delay live in the Arena,
// which owns the Box2D world; this is the per-pair rule they all use.
#pragma once
#include "sim/world/random.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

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

// A track of `team`'s picture refreshed from a detected enemy: true position
// plus Gaussian position_noise (one normal() per axis, only when noise > 0),
// heading, and the step it was seen.
void refresh_track(Track& tr, const UavState& enemy, double position_noise, int step, Rng& rng);

// Passive sensing (electronic_warfare.h): the nearest fighter of `team` whose
// receiver hears `emitter`'s radar marks the track passive with the bearing
// from that receiver (plus bearing_noise, one normal() when > 0) and the
// radar's frequency. Nothing happens when no receiver hears it or EW is off.
void sense_passive(const WorldState& ws, int team, const UavState& emitter, const EwParams& ew,
                   double bearing_noise, Rng& rng, Track& tr);

}  // namespace skyisle::sim
