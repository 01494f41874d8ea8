// sim/scenario/spawn.h — initial formations (paper 4.3): red on the left facing +x, blue
// on the right facing -x, mirror-identical, recon at the formation centre with
// fighters around them, each UAV jittered inside the spawn radius.
#pragma once
#include <span>

#include "sim/world/random.h"
#include "sim/scenario/scenario.h"
#include "sim/world/types.h"

namespace skyisle::sim {

// Slot order of a team (also what Arena and observations use): fighters take
// slots 0..N-R-1, recon the last R slots.
inline bool is_recon_slot(const TeamParams& t, int unit) { return unit >= t.size - t.recon; }

// Formation offsets for a team facing +x, centred at (0, 0), one per slot.
//   Line:   everyone on one line across the heading, recon in the middle.
//   Wedge:  recon in a column at the centre; fighters on two arms of a V whose
//           apex points forward (rank k: x = spacing (1 - 0.8 (k-1)),
//           y = +-spacing (R/2 + 0.8 k)).
//   Circle: recon in the middle, fighters on a ring of radius
//           max(2 spacing, nF spacing / 2 pi).
void formation_offsets(const TeamParams& team, std::span<Vec2> out);

struct SpawnPose {
  Vec2 pos;
  double heading = 0;
};

// Poses of both teams: red = centre_red + offset + jitter, blue = the mirror
// image (x -> -x of the same offset + jitter) around centre_blue, so the two
// formations are mirror-identical. Jitter is uniform in a disc of the red team's
// spawn_radius, drawn from `rng` (red slot order). Positions are clamped into
// the map with a margin of `margin` units. Requires red.size == blue.size for
// exact mirroring; with unequal sizes blue draws its own extra jitter.
void spawn_poses(const Scenario& s, Rng& rng, double margin, std::span<SpawnPose> red,
                 std::span<SpawnPose> blue);

}  // namespace skyisle::sim
