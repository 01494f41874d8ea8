// sim/world/flight.h — the bank-to-turn flight model of one UAV (paper 3.2).
#pragma once
#include "sim/scenario/scenario.h"
#include "sim/world/types.h"
#include "sim/world/world.h"

namespace skyisle::sim {

// Advances roll, heading and speed of `s` by one step from the continuous
// commands (clamped to [-1, 1]) and returns the velocity (u/step) the position
// integrates with. Equations (paper 3.2, coordinated turn tan(phi) g / v,
// normalised so full bank gives the type's max heading change at any speed):
//   phi'   = clamp(phi + r_cmd * max_roll_rate, -max_roll, +max_roll)
//   psi'   = wrap(psi + max_turn * tan(phi') / tan(max_roll))
//   v'     = clamp(v + F_cmd * max_accel, min_speed, max_speed)
//   (x, y) += v' (cos psi', sin psi')          (done by the Box2D body)
// Positive roll turns counter-clockwise (heading increases).
Vec2 advance_flight(UavState& s, float roll_cmd, float thrust_cmd, const UavTypeParams& type,
                    const FlightParams& flight);

// Turn radius at full bank in the continuous limit: v / max_turn.
inline double full_bank_turn_radius(double speed, double max_turn) { return speed / max_turn; }

}  // namespace skyisle::sim
