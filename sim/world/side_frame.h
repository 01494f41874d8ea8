// sim/world/side_frame.h — the side-symmetric (team-relative) frame. Spawns are mirror
// images across the map's vertical centre line (paper 4.3), so each team sees
// the battle as if it were red: red's frame is the world frame, blue's frame is
// the world mirrored in x (x -> W - x). Under that mirror a heading psi becomes
// pi - psi (cos flips, sin stays), every bearing and relative heading seen from
// a unit changes sign (cos stays, sin flips), and roll changes sign because a
// counter-clockwise turn becomes a clockwise one (flight.h). Distances,
// frequencies, masks and slot order are unchanged. An actor trained as red can
// thus fly blue: it reads blue's observation (already in blue's frame,
// observation_writer.h) and its action is brought back with to_world_action.
#pragma once
#include "sim/world/action.h"
#include "sim/world/types.h"

namespace skyisle::sim {

// +1 for red (identity), -1 for blue: the factor applied to world x offsets,
// cos(heading) and roll/roll-rate when going between the world and the team
// frame. Multiplying by +1.0 is exact, so red's numbers are the world's bit for bit.
inline double frame_sign(int team) { return team == 1 ? -1.0 : 1.0; }

// Position x in `team`'s frame for a map of width W (the mirror is its own inverse).
inline double to_team_x(double x, double W, int team) { return team == 1 ? W - x : x; }
// Heading in `team`'s frame: pi - psi for blue, wrapped to (-pi, pi].
inline double to_team_heading(double heading, int team) {
  return team == 1 ? wrap_angle(kPi - heading) : heading;
}
inline Vec2 to_team_pos(Vec2 p, double W, int team) { return {to_team_x(p.x, W, team), p.y}; }

// An action chosen in `team`'s frame, as the world executes it: identity for
// red; for blue the roll-rate command changes sign (thrust, radar, jammer and
// attack slot are frame-free). Also the inverse (world -> team frame).
UavAction to_world_action(const UavAction& a, int team);

}  // namespace skyisle::sim
