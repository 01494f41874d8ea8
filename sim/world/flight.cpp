// sim/world/flight.cpp — bank-to-turn integration (paper 3.2); equations in flight.h.
#include "sim/world/flight.h"

#include <algorithm>
#include <cmath>

namespace skyisle::sim {

Vec2 advance_flight(UavState& s, float roll_cmd, float thrust_cmd, const UavTypeParams& type,
                    const FlightParams& flight) {
  const double r = std::clamp(double(roll_cmd), -1.0, 1.0);
  const double f = std::clamp(double(thrust_cmd), -1.0, 1.0);
  // Roll integrates the roll-rate command and is clamped to the bank limit.
  const double roll = std::clamp(double(s.roll) + r * flight.max_roll_rate, -flight.max_roll,
                                 flight.max_roll);
  // Coordinated turn: psi_dot = g tan(phi) / v. Normalising by tan(max_roll)
  // removes g and v so that full bank always gives max_turn (paper Table 3,
  // MACA-2D turn_range), independent of speed.
  const double turn = type.max_turn * std::tan(roll) / std::tan(flight.max_roll);
  const double heading = wrap_angle(double(s.heading) + turn);
  const double speed = std::clamp(double(s.speed) + f * flight.max_accel, type.min_speed,
                                  type.max_speed);
  s.roll = float(roll);
  s.heading = float(heading);
  s.speed = float(speed);
  return {speed * std::cos(heading), speed * std::sin(heading)};
}

}  // namespace skyisle::sim
