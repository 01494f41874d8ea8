// sim/world/electronic_warfare.h — MaCA-style electronic warfare (on by default;
// parameters: `ew` in docs/scenario-reference.md).
// K frequency points; a fighter's jammer spot-jams one frequency (action 1..K)
// or barrages all (action K+1) inside jam_range and the jam_sector half-angle
// around its heading. A radar inside that zone, switched on, has its range
// multiplied by spot_factor when spot-jammed on its own frequency, by
// barrage_factor under barrage; several jammers: the strongest (smallest)
// factor wins. Jammer receivers sense enemy radars passively (bearing and
// frequency, no distance) within passive_range. Our choice: every alive fighter
// carries a receiver that works whether its own jammer is on or off (a receiver
// listens; it does not need to transmit).
#pragma once
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

inline bool jammer_is_barrage(int jammer, int frequencies) { return jammer == frequencies + 1; }
inline bool jammer_is_spot(int jammer, int frequencies) { return jammer >= 1 && jammer <= frequencies; }

// Range factor (1 = unaffected) that `jammer` imposes on the radar of `radar_unit`.
// Both must be alive, of opposite teams; the jammer a fighter with its jammer on.
double jam_factor(const UavState& jammer, const UavState& radar_unit, const EwParams& ew);
// Same, with the jammer's heading given as (cos, sin): the Arena computes those
// once per unit and step, so the sector test is a dot product, not an atan2.
double jam_factor(const UavState& jammer, double cos_heading, double sin_heading,
                  const UavState& radar_unit, const EwParams& ew);

// True when a receiver at `receiver` senses the radar of `emitter` (on, in range).
bool passive_senses(const UavState& receiver, const UavState& emitter, const EwParams& ew);

// The EW pass of one step: for every uav slot r with its radar on, jam[r] is the
// smallest factor any alive enemy jammer imposes (1 when none, or EW off) and
// jam_by[r] that jammer's slot (-1 when none; the lowest slot wins ties).
// cos_h/sin_h: every slot's heading direction this step.
void strongest_jammers(const WorldState& ws, const double* cos_h, const double* sin_h,
                       const EwParams& ew, float* jam, int16_t* jam_by);

}  // namespace skyisle::sim
