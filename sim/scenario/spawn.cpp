// sim/scenario/spawn.cpp — formations and mirrored jitter (paper 4.3); see spawn.h.
#include "sim/scenario/spawn.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace skyisle::sim {

void formation_offsets(const TeamParams& team, std::span<Vec2> out) {
  const int n = int(out.size());
  const int recon = std::clamp(team.recon, 0, n);
  const int fighters = n - recon;
  const double sp = team.spacing;
  // Recon: a short column across the heading, centred at the origin.
  for (int j = 0; j < recon; ++j) {
    out[size_t(fighters + j)] = {0.0, (j - 0.5 * (recon - 1)) * sp};
  }
  for (int i = 0; i < fighters; ++i) {
    const int rank = i / 2 + 1;
    const double side = (i % 2 == 0) ? 1.0 : -1.0;
    Vec2 o;
    switch (team.formation) {
      case Formation::Line:
        o = {0.0, side * sp * (0.5 * recon + rank - 0.5)};
        break;
      case Formation::Wedge:
        o = {sp * (1.0 - 0.8 * (rank - 1)), side * sp * (0.5 * recon + 0.8 * rank)};
        break;
      case Formation::Circle: {
        const double radius = std::max(2.0 * sp, fighters * sp / (2.0 * kPi));
        const double a = 2.0 * kPi * i / std::max(1, fighters);
        o = {radius * std::cos(a), radius * std::sin(a)};
        break;
      }
    }
    out[size_t(i)] = o;
  }
}

namespace {
Vec2 disc_jitter(Rng& rng, double radius) {
  // Uniform in the disc: r = R sqrt(u1), theta = 2 pi u2.
  const double r = radius * std::sqrt(rng.uniform_double());
  const double a = 2.0 * kPi * rng.uniform_double();
  return {r * std::cos(a), r * std::sin(a)};
}
Vec2 clamp_to_map(Vec2 p, Vec2 map, double margin) {
  return {std::clamp(p.x, margin, map.x - margin), std::clamp(p.y, margin, map.y - margin)};
}
}  // namespace

void spawn_poses(const Scenario& s, Rng& rng, double margin, std::span<SpawnPose> red,
                 std::span<SpawnPose> blue) {
  constexpr size_t kMaxStack = 256;
  Vec2 stack_off[kMaxStack];
  const Vec2 cr = s.spawn_center(0);
  const Vec2 cb = s.spawn_center(1);
  // Red: offsets of the red formation plus jitter; remember the jittered
  // offsets so blue can mirror them exactly.
  const size_t nr = red.size();
  const size_t nb = blue.size();
  Vec2 red_local[kMaxStack];
  const bool on_stack = nr <= kMaxStack && nb <= kMaxStack;
  std::vector<Vec2> heap_off, heap_local;  // only for teams above 256 (reset, not step)
  Vec2* off = stack_off;
  Vec2* local = red_local;
  if (!on_stack) {
    heap_off.resize(std::max(nr, nb));
    heap_local.resize(std::max(nr, nb));
    off = heap_off.data();
    local = heap_local.data();
  }
  formation_offsets(s.red, std::span<Vec2>(off, nr));
  for (size_t i = 0; i < nr; ++i) {
    local[i] = off[i] + disc_jitter(rng, s.red.spawn_radius);
    red[i] = {clamp_to_map(cr + local[i], s.map_size, margin), 0.0};
  }
  formation_offsets(s.blue, std::span<Vec2>(off, nb));
  for (size_t i = 0; i < nb; ++i) {
    Vec2 l;
    if (i < nr && s.blue.size == s.red.size && s.blue.recon == s.red.recon &&
        s.blue.formation == s.red.formation && s.blue.spacing == s.red.spacing) {
      l = local[i];  // mirror-identical (paper 4.3)
    } else {
      l = off[i] + disc_jitter(rng, s.blue.spawn_radius);
    }
    blue[i] = {clamp_to_map(cb + Vec2{-l.x, l.y}, s.map_size, margin), kPi};
  }
}

}  // namespace skyisle::sim
