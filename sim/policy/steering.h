// sim/policy/steering.h — turns a desired heading and speed into the continuous action
// (roll-rate, thrust) of the bank-to-turn model (paper 3.2, sim/world/flight.h), plus
// the boundary and terrain avoidance the rule-based expert steers with.
#pragma once
#include <span>

#include "sim/world/action.h"
#include "sim/scenario/geometry.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

struct SteeringLimits {
  double max_turn = 0.26;       // rad/step at full bank
  double max_roll = 0.5236;     // rad
  double max_roll_rate = 0.2618;// rad/step at roll command 1
  double max_accel = 0.5;       // u/step^2 at thrust 1
  double min_speed = 2, max_speed = 6;
};
SteeringLimits steering_limits(const Scenario& s, UavType type);

// Small controller inverting flight.h: the heading error asks for a turn rate
// (half the error per step, capped at max_turn, so the two-step roll lag does
// not overshoot); the turn rate gives the bank phi* = atan(rate/max_turn *
// tan(max_roll)) of the coordinated-turn relation; the roll-rate command moves
// roll toward phi* in one step where possible. Thrust is a one-step P
// controller on speed.
void steer(const UavState& u, double desired_heading, double desired_speed,
           const SteeringLimits& lim, UavAction& out);

// A repulsive vector that grows from 0 at `margin` to 1 at the map edge (the
// edge is a wall), pointing into the map.
Vec2 edge_repulsion(Vec2 pos, Vec2 map_size, double margin);

// Repulsion from solid islands: for each outline whose boundary lies within
// `margin` of `pos`, a vector away from the nearest boundary point, scaled
// from 0 at `margin` to 1 at contact (2 when inside).
Vec2 terrain_repulsion(Vec2 pos, std::span<const Polygon> solids, double margin);

// Distance from `p` to segment ab, and the nearest point.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b, Vec2* nearest = nullptr);

}  // namespace skyisle::sim
