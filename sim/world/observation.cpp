// sim/world/observation.cpp — observation layout and writer (paper 3.3 (4)-(5),
// posture reconstruction). Every value is normalised to about [-1, 1]; absent
// or unseen slots are 0 with their mask 0. W, H = map size, diag = sqrt(W^2+H^2),
// K = EW frequency points, psi = own heading. "bearing" is the direction to the
// other object relative to psi (cos, sin); "rel heading" is its heading - psi.
// Everything is in the observing team's frame (sim/world/side_frame.h): red's is the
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
#include "sim/world/observation_writer.h"

#include <algorithm>
#include <iterator>
#include <cmath>
#include <string>

#include "sim/world/side_frame.h"

namespace skyisle::sim {

namespace {

// The layout table: every block's fields in index order, with whether a recon
// has the field (fighter-only fields are dropped from a recon's vector, the
// later fields moving up). Offsets and names are both generated from it.
//   X(name, recon_has_it)
#define SKYISLE_OBS_OWN(X)                                                        \
  X(alive, true) X(x, true) X(y, true) X(cos_heading, true) X(sin_heading, true) \
  X(speed, true) X(roll, true) X(hp, true) X(radar_on, true) X(radar_freq, true) \
  X(jammer_on, false) X(barrage, false) X(jam_freq, false) X(missiles, false)     \
  X(cooldown, false)
#define SKYISLE_OBS_FRIEND(X) X(alive, true) X(distance, true) X(cos_bearing, true) X(sin_bearing, true)
#define SKYISLE_OBS_ENEMY(X)                                                            \
  X(seen, true) X(distance, true) X(cos_bearing, true) X(sin_bearing, true)             \
  X(cos_rel_heading, true) X(sin_rel_heading, true) X(radar_freq, true)                 \
  X(attackable, false) X(passive, true) X(cos_passive_bearing, true) X(sin_passive_bearing, true)
#define SKYISLE_OBS_OBJECTIVE(X)                                                 \
  X(cos_bearing, true) X(sin_bearing, true) X(distance, true) X(inside, true)     \
  X(our_progress, true) X(their_progress, true)

struct FieldDef {
  const char* name;
  bool recon;
};
#define SKYISLE_OBS_DEF(n, r) FieldDef{#n, r},
#define SKYISLE_OBS_ENUM(n, r) n,
constexpr FieldDef kOwnDefs[] = {SKYISLE_OBS_OWN(SKYISLE_OBS_DEF)};
constexpr FieldDef kFriendDefs[] = {SKYISLE_OBS_FRIEND(SKYISLE_OBS_DEF)};
constexpr FieldDef kEnemyDefs[] = {SKYISLE_OBS_ENEMY(SKYISLE_OBS_DEF)};
constexpr FieldDef kObjectiveDefs[] = {SKYISLE_OBS_OBJECTIVE(SKYISLE_OBS_DEF)};
// Field indices of each block (Own::x, Enemy::passive, ...).
struct Own { enum : int { SKYISLE_OBS_OWN(SKYISLE_OBS_ENUM) }; };
struct Friend { enum : int { SKYISLE_OBS_FRIEND(SKYISLE_OBS_ENUM) }; };
struct Enemy { enum : int { SKYISLE_OBS_ENEMY(SKYISLE_OBS_ENUM) }; };
struct Objective { enum : int { SKYISLE_OBS_OBJECTIVE(SKYISLE_OBS_ENUM) }; };
#undef SKYISLE_OBS_DEF
#undef SKYISLE_OBS_ENUM

// Offset of every field inside its block for one unit type (-1: not present).
template <size_t N>
struct BlockOffsets {
  int at[N] = {};
  int size = 0;
  constexpr BlockOffsets(const FieldDef (&defs)[N], bool fighter) {
    for (size_t i = 0; i < N; ++i) at[i] = (fighter || defs[i].recon) ? size++ : -1;
  }
  constexpr int operator[](int field) const { return at[field]; }
};
template <size_t N>
constexpr BlockOffsets<N> offsets_of(const FieldDef (&defs)[N], bool fighter) {
  return BlockOffsets<N>(defs, fighter);
}
// [0] fighter, [1] recon (UavType order).
constexpr BlockOffsets<std::size(kOwnDefs)> kOwn[2] = {offsets_of(kOwnDefs, true), offsets_of(kOwnDefs, false)};
constexpr BlockOffsets kFriend = offsets_of(kFriendDefs, true);
constexpr BlockOffsets<std::size(kEnemyDefs)> kEnemy[2] = {offsets_of(kEnemyDefs, true), offsets_of(kEnemyDefs, false)};
constexpr BlockOffsets kObjective = offsets_of(kObjectiveDefs, true);
static_assert(kOwn[0].size == 15 && kOwn[1].size == 10, "index map above: own block sizes");
static_assert(kEnemy[0].size == 11 && kEnemy[1].size == 10, "index map above: enemy strides");
static_assert(kEnemy[0][Enemy::passive] == 8 && kEnemy[1][Enemy::passive] == 7, "index map above");
static_assert(kFriend.size == 4 && kObjective.size == 6, "index map above");

template <size_t N>
void add_names(std::vector<std::string>& out, const std::string& prefix, const FieldDef (&defs)[N],
               bool fighter) {
  for (const FieldDef& d : defs)
    if (fighter || d.recon) out.push_back(prefix + d.name);
}

}  // namespace

ObservationLayout make_observation_layout(const Scenario& s, int team, UavType type) {
  ObservationLayout L;
  L.type = type;
  const bool fighter = type == UavType::Fighter;
  const int ti = int(type);
  L.own = 0;
  L.own_size = kOwn[ti].size;
  L.friends = L.own + L.own_size;
  L.friend_stride = kFriend.size;
  L.friend_count = s.team(team).size - 1;
  L.enemies = L.friends + L.friend_stride * L.friend_count;
  L.enemy_stride = kEnemy[ti].size;
  L.enemy_count = s.team(other_team(team)).size;
  L.objective = L.enemies + L.enemy_stride * L.enemy_count;
  L.objective_size = kObjective.size;
  L.size = L.objective + L.objective_size;
  L.names.reserve(size_t(L.size));
  add_names(L.names, "own.", kOwnDefs, fighter);
  for (int f = 0; f < L.friend_count; ++f)
    add_names(L.names, "friend[" + std::to_string(f) + "].", kFriendDefs, true);
  for (int e = 0; e < L.enemy_count; ++e)
    add_names(L.names, "enemy[" + std::to_string(e) + "].", kEnemyDefs, fighter);
  add_names(L.names, "objective.", kObjectiveDefs, true);
  return L;
}

void write_observation(const Scenario& s, const WorldState& ws, const ObservationLayout& L,
                       const ObjectiveView& obj, int team, int unit, float* out,
                       const float* track_dir) {
  for (int i = 0; i < L.size; ++i) out[i] = 0.0f;
  const UavState& me = ws.uav(team, unit);
  if (!me.alive) return;
  const bool fighter = L.type == UavType::Fighter;
  const auto& OWN = kOwn[int(L.type)];
  const auto& EN = kEnemy[int(L.type)];
  const UavTypeParams& tp = s.uav(me.type);
  const int K = std::max(1, s.ew.frequencies);
  const double W = s.map_size.x, H = s.map_size.y;
  const double inv_diag = 1.0 / std::sqrt(W * W + H * H);
  // Team frame (side_frame.h): world x offsets and cos(heading) of every
  // object are multiplied by sx (+1 red, exact; -1 blue), roll changes sign.
  const double sx = frame_sign(team);
  const double ch = sx * std::cos(double(me.heading)), sh = std::sin(double(me.heading));

  float* o = out + L.own;
  o[OWN[Own::alive]] = 1.0f;
  o[OWN[Own::x]] = float(to_team_x(me.x, W, team) / W);
  o[OWN[Own::y]] = float(me.y / H);
  o[OWN[Own::cos_heading]] = float(ch);
  o[OWN[Own::sin_heading]] = float(sh);
  o[OWN[Own::speed]] = float(me.speed / tp.max_speed);
  o[OWN[Own::roll]] = float(sx * me.roll / s.flight.max_roll);
  o[OWN[Own::hp]] = float(me.hp / tp.hit_points);
  o[OWN[Own::radar_on]] = me.radar != 0 ? 1.0f : 0.0f;
  o[OWN[Own::radar_freq]] = float(me.radar) / float(K);
  if (fighter) {
    const bool is_barrage = me.jammer == K + 1;
    o[OWN[Own::jammer_on]] = me.jammer != 0 ? 1.0f : 0.0f;
    o[OWN[Own::barrage]] = is_barrage ? 1.0f : 0.0f;
    o[OWN[Own::jam_freq]] = (me.jammer != 0 && !is_barrage) ? float(me.jammer) / float(K) : 0.0f;
    o[OWN[Own::missiles]] = s.combat.missiles > 0 ? float(me.missiles) / float(s.combat.missiles) : 0.0f;
    o[OWN[Own::cooldown]] =
        s.combat.cooldown_steps > 0 ? float(me.cooldown) / float(s.combat.cooldown_steps) : 0.0f;
  }

  // Relative geometry: the vector to the other object rotated into the body frame.
  struct Rel {
    float distance, cos_bearing, sin_bearing;
  };
  auto relative = [&](double dx, double dy) {
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d > 1e-9)
      return Rel{float(d * inv_diag), float((dx * ch + dy * sh) / d), float((-dx * sh + dy * ch) / d)};
    return Rel{float(d * inv_diag), 1.0f, 0.0f};
  };
  auto put = [](float* dst, int at_distance, int at_cos, int at_sin, const Rel& r) {
    dst[at_distance] = r.distance;
    dst[at_cos] = r.cos_bearing;
    dst[at_sin] = r.sin_bearing;
  };

  float* f = out + L.friends;
  for (int u = 0, k = 0; u < ws.team_size[team]; ++u) {
    if (u == unit) continue;
    const UavState& fr = ws.uav(team, u);
    float* dst = f + k * L.friend_stride;
    ++k;
    if (!fr.alive) continue;
    dst[kFriend[Friend::alive]] = 1.0f;
    put(dst, kFriend[Friend::distance], kFriend[Friend::cos_bearing], kFriend[Friend::sin_bearing],
        relative(sx * (double(fr.x) - me.x), double(fr.y) - me.y));
  }

  const auto& tracks = ws.tracks[team];
  const CombatParams& c = s.combat;
  const bool can_fire = fighter && me.missiles > 0 && me.cooldown == 0;
  for (int e = 0; e < L.enemy_count; ++e) {
    const Track& t = tracks[size_t(e)];
    float* dst = out + L.enemies + e * L.enemy_stride;
    if (t.seen) {
      dst[EN[Enemy::seen]] = 1.0f;
      const double dx = sx * (double(t.x) - me.x), dy = double(t.y) - me.y;
      const Rel r = relative(dx, dy);
      put(dst, EN[Enemy::distance], EN[Enemy::cos_bearing], EN[Enemy::sin_bearing], r);
      // cos/sin(theta - psi) by the angle-difference identities.
      const double ct = sx * (track_dir ? track_dir[2 * e] : std::cos(double(t.heading)));
      const double st = track_dir ? track_dir[2 * e + 1] : std::sin(double(t.heading));
      dst[EN[Enemy::cos_rel_heading]] = float(ct * ch + st * sh);
      dst[EN[Enemy::sin_rel_heading]] = float(st * ch - ct * sh);
      if (fighter && can_fire) {
        // The attack envelope of sim/world/combat.h (attack_envelope) on the team picture,
        // with the cone tested on the cosine of the body-frame bearing computed above
        // instead of on the angle: the two round differently at the cone's edge, and
        // the observation must stay bit for bit what the trained policies were given.
        const double d2 = dx * dx + dy * dy;
        bool ok = d2 <= c.weapon_range * c.weapon_range;
        if (ok && c.attack_cone < kPi && d2 > 0.0) {
          // cos of the off-boresight angle from the body-frame bearing
          ok = double(r.cos_bearing) >= std::cos(c.attack_cone);
        }
        dst[EN[Enemy::attackable]] = ok ? 1.0f : 0.0f;
      }
    }
    dst[EN[Enemy::radar_freq]] = float(t.radar) / float(K);
    if (t.passive) {
      dst[EN[Enemy::passive]] = 1.0f;
      const double cb = sx * std::cos(double(t.passive_bearing));
      const double sb = std::sin(double(t.passive_bearing));
      dst[EN[Enemy::cos_passive_bearing]] = float(cb * ch + sb * sh);
      dst[EN[Enemy::sin_passive_bearing]] = float(sb * ch - cb * sh);
    }
  }

  float* ob = out + L.objective;
  if (obj.exists) {
    put(ob, kObjective[Objective::distance], kObjective[Objective::cos_bearing],
        kObjective[Objective::sin_bearing], relative(sx * (obj.center.x - me.x), obj.center.y - me.y));
    ob[kObjective[Objective::inside]] = obj.inside.empty() ? 0.0f : float(obj.inside[size_t(ws.slot(team, unit))]);
    const float p = ws.capture_progress;
    ob[kObjective[Objective::our_progress]] = ws.capture_holder == team ? p : 0.0f;
    ob[kObjective[Objective::their_progress]] = ws.capture_holder == other_team(team) ? p : 0.0f;
  }
}

}  // namespace skyisle::sim
