// sim/world/observation_writer.h — builds the ObservationLayout of a unit type and
// writes one unit's observation vector from its team's picture (paper 3.3
// (4)-(5)). The index map is the table comment at the top of observation.cpp.
#pragma once
#include <cstdint>
#include <span>

#include "sim/world/observation.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

// Layout for a unit of `type` on `team`: friend_count = own team size - 1,
// enemy_count = other team size. Sizes depend only on the team sizes.
ObservationLayout make_observation_layout(const Scenario& s, int team, UavType type);

struct ObjectiveView {
  bool exists = false;
  Vec2 center;                            // centre of the objective island
  std::span<const uint8_t> inside;        // per uav slot: centre inside the zone
};

// Writes layout.size floats. A dead unit gets all zeros. Enemies are read only
// from ws.tracks[team] (never their true state). track_dir, when given, holds
// (cos, sin) of every track's heading (the Arena computes them once per step).
void write_observation(const Scenario& s, const WorldState& ws, const ObservationLayout& layout,
                       const ObjectiveView& obj, int team, int unit, float* out,
                       const float* track_dir = nullptr);

}  // namespace skyisle::sim
