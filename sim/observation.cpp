// sim/observation.cpp — observation layout and writer (paper 3.3 (4)-(5),
// posture reconstruction). Every value is normalised to about [-1, 1]; absent
// or unseen slots are 0 with their mask 0. W, H = map size, diag = sqrt(W^2+H^2),
// K = EW frequency points, psi = own heading. "bearing" is the direction to the
// other object relative to psi (cos, sin); "rel heading" is its heading - psi.
// Everything is in the observing team's frame (sim/side_frame.h): red's is the
// world, blue's is the world mirrored in x, so both teams see the battle as red.
//
// Index map (fighter; recon drops the marked * fields):
//  own block
//   0 alive            1 x / W            2 y / H            3 cos psi
//   4 sin psi          5 speed / max_speed 6 roll / max_roll  7 hp / max_hp
//   8 radar_on         9 radar_freq / K  10 *jammer_on       11 *barrage
//  12 *jam_freq / K (0 off or barrage)   13 *missiles / max  14 *cooldown / max
//   fighter own_size 15, recon own_size 10
//  friends block: every other slot of the own team in slot order, 4 floats each
//   +0 alive  +1 distance / diag  +2 cos bearing  +3 sin bearing
//  enemies block: every enemy slot, fighter stride 11, recon stride 10
//   +0 seen (in the team picture)  +1 distance / diag  +2 cos bearing  +3 sin bearing
//   +4 cos rel heading  +5 sin rel heading  +6 observed radar freq / K
//   fighter: +7 attackable (seen, inside weapon range and cone by the picture,
//            missile left, no cooldown); then (recon from +7):
//   +8 passive (a friendly receiver senses its radar) +9 cos passive bearing
//   +10 sin passive bearing
//  objective block (6): +0 cos bearing  +1 sin bearing  +2 distance / diag
//   +3 inside  +4 our capture progress  +5 their capture progress
//   (all 0 when the scenario has no objective)
#include "sim/observation_writer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/side_frame.h"

namespace skyisle::sim {

namespace {
constexpr int kFriendStride = 4;
constexpr int kObjectiveSize = 6;
}  // namespace

ObservationLayout make_observation_layout(const Scenario& s, int team, UavType type) {
  ObservationLayout L;
  L.type = type;
  const bool fighter = type == UavType::Fighter;
  L.own = 0;
  L.own_size = fighter ? 15 : 10;
  L.friends = L.own + L.own_size;
  L.friend_stride = kFriendStride;
  L.friend_count = s.team(team).size - 1;
  L.enemies = L.friends + L.friend_stride * L.friend_count;
  L.enemy_stride = fighter ? 11 : 10;
  L.enemy_count = s.team(other_team(team)).size;
  L.objective = L.enemies + L.enemy_stride * L.enemy_count;
  L.objective_size = kObjectiveSize;
  L.size = L.objective + L.objective_size;
  L.names.reserve(size_t(L.size));
  const char* own_names[] = {"own.alive",     "own.x",          "own.y",        "own.cos_heading",
                             "own.sin_heading", "own.speed",    "own.roll",     "own.hp",
                             "own.radar_on",  "own.radar_freq", "own.jammer_on", "own.barrage",
                             "own.jam_freq",  "own.missiles",   "own.cooldown"};
  for (int i = 0; i < L.own_size; ++i) L.names.emplace_back(own_names[i]);
  const char* fr[] = {"alive", "distance", "cos_bearing", "sin_bearing"};
  for (int f = 0; f < L.friend_count; ++f)
    for (const char* n : fr) L.names.push_back("friend[" + std::to_string(f) + "]." + n);
  const char* en_f[] = {"seen", "distance", "cos_bearing", "sin_bearing", "cos_rel_heading",
                        "sin_rel_heading", "radar_freq", "attackable", "passive",
                        "cos_passive_bearing", "sin_passive_bearing"};
  for (int e = 0; e < L.enemy_count; ++e)
    for (int k = 0; k < 11; ++k) {
      if (!fighter && k == 7) continue;
      L.names.push_back("enemy[" + std::to_string(e) + "]." + en_f[k]);
    }
  const char* ob[] = {"objective.cos_bearing", "objective.sin_bearing", "objective.distance",
                      "objective.inside",      "objective.our_progress", "objective.their_progress"};
  for (const char* n : ob) L.names.emplace_back(n);
  return L;
}

void write_observation(const Scenario& s, const WorldState& ws, const ObservationLayout& L,
                       const ObjectiveView& obj, int team, int unit, float* out,
                       const float* track_dir) {
  for (int i = 0; i < L.size; ++i) out[i] = 0.0f;
  const UavState& me = ws.uav(team, unit);
  if (!me.alive) return;
  const bool fighter = L.type == UavType::Fighter;
  const UavTypeParams& tp = s.uav(me.type);
  const int K = std::max(1, s.ew.frequencies);
  const double W = s.map_size.x, H = s.map_size.y;
  const double inv_diag = 1.0 / std::sqrt(W * W + H * H);
  // Team frame (side_frame.h): world x offsets and cos(heading) of every
  // object are multiplied by sx (+1 red, exact; -1 blue), roll changes sign.
  const double sx = frame_sign(team);
  const double ch = sx * std::cos(double(me.heading)), sh = std::sin(double(me.heading));

  float* o = out + L.own;
  o[0] = 1.0f;
  o[1] = float(to_team_x(me.x, W, team) / W);
  o[2] = float(me.y / H);
  o[3] = float(ch);
  o[4] = float(sh);
  o[5] = float(me.speed / tp.max_speed);
  o[6] = float(sx * me.roll / s.flight.max_roll);
  o[7] = float(me.hp / tp.hit_points);
  o[8] = me.radar != 0 ? 1.0f : 0.0f;
  o[9] = float(me.radar) / float(K);
  if (fighter) {
    const bool barrage = me.jammer == K + 1;
    o[10] = me.jammer != 0 ? 1.0f : 0.0f;
    o[11] = barrage ? 1.0f : 0.0f;
    o[12] = (me.jammer != 0 && !barrage) ? float(me.jammer) / float(K) : 0.0f;
    o[13] = s.combat.missiles > 0 ? float(me.missiles) / float(s.combat.missiles) : 0.0f;
    o[14] = s.combat.cooldown_steps > 0 ? float(me.cooldown) / float(s.combat.cooldown_steps) : 0.0f;
  }

  // Relative geometry: the vector to the other object rotated into the body frame.
  auto bearing = [&](double dx, double dy, float* dst) {
    const double d = std::sqrt(dx * dx + dy * dy);
    dst[0] = float(d * inv_diag);
    if (d > 1e-9) {
      dst[1] = float((dx * ch + dy * sh) / d);
      dst[2] = float((-dx * sh + dy * ch) / d);
    } else {
      dst[1] = 1.0f;
      dst[2] = 0.0f;
    }
  };

  float* f = out + L.friends;
  for (int u = 0, k = 0; u < ws.team_size[team]; ++u) {
    if (u == unit) continue;
    const UavState& fr = ws.uav(team, u);
    float* dst = f + k * L.friend_stride;
    ++k;
    if (!fr.alive) continue;
    dst[0] = 1.0f;
    bearing(sx * (double(fr.x) - me.x), double(fr.y) - me.y, dst + 1);
  }

  const auto& tracks = ws.tracks[team];
  const CombatParams& c = s.combat;
  const bool can_fire = fighter && me.missiles > 0 && me.cooldown == 0;
  for (int e = 0; e < L.enemy_count; ++e) {
    const Track& t = tracks[size_t(e)];
    float* dst = out + L.enemies + e * L.enemy_stride;
    if (t.seen) {
      dst[0] = 1.0f;
      const double dx = sx * (double(t.x) - me.x), dy = double(t.y) - me.y;
      bearing(dx, dy, dst + 1);
      // cos/sin(theta - psi) by the angle-difference identities.
      const double ct = sx * (track_dir ? track_dir[2 * e] : std::cos(double(t.heading)));
      const double st = track_dir ? track_dir[2 * e + 1] : std::sin(double(t.heading));
      dst[4] = float(ct * ch + st * sh);
      dst[5] = float(st * ch - ct * sh);
      if (fighter && can_fire) {
        const double d2 = dx * dx + dy * dy;
        bool ok = d2 <= c.weapon_range * c.weapon_range;
        if (ok && c.attack_cone < kPi && d2 > 0.0) {
          // cos of the off-boresight angle from the body-frame bearing
          ok = double(dst[2]) >= std::cos(c.attack_cone);
        }
        dst[7] = ok ? 1.0f : 0.0f;
      }
    }
    dst[6] = float(t.radar) / float(K);
    float* pas = dst + (fighter ? 8 : 7);
    if (t.passive) {
      pas[0] = 1.0f;
      const double cb = sx * std::cos(double(t.passive_bearing));
      const double sb = std::sin(double(t.passive_bearing));
      pas[1] = float(cb * ch + sb * sh);
      pas[2] = float(sb * ch - cb * sh);
    }
  }

  float* ob = out + L.objective;
  if (obj.exists) {
    float tmp[3];
    bearing(sx * (obj.center.x - me.x), obj.center.y - me.y, tmp);
    ob[0] = tmp[1];
    ob[1] = tmp[2];
    ob[2] = tmp[0];
    ob[3] = obj.inside.empty() ? 0.0f : float(obj.inside[size_t(ws.slot(team, unit))]);
    const float p = ws.capture_progress;
    ob[4] = ws.capture_holder == team ? p : 0.0f;
    ob[5] = ws.capture_holder == other_team(team) ? p : 0.0f;
  }
}

}  // namespace skyisle::sim
