// sim/policy/policy_rule.cpp — the rule-based expert (paper 3.3); overview in policy_rule.h.
#include "sim/policy/policy_rule.h"

#include <algorithm>
#include <cmath>

#include "sim/scenario/spawn.h"

namespace skyisle::sim {

namespace {

Vec2 unit_vec(double a) { return {std::cos(a), std::sin(a)}; }
Vec2 normalized(Vec2 v) {
  const double l = length(v);
  return l > 1e-9 ? v * (1.0 / l) : Vec2{0, 0};
}
Vec2 pos_of(const UavState& u) { return {double(u.x), double(u.y)}; }

}  // namespace

RulePolicy::RulePolicy(RuleParams p) : p_(p) {}

void RulePolicy::reset(const Arena& arena, int team, uint64_t seed) {
  reset(arena.scenario(), team, seed);
}

void RulePolicy::act(const Arena& arena, int team, std::span<UavAction> out) {
  act(arena.scenario(), arena.state(), team, out);
}

void RulePolicy::reset(const Scenario& s, int team, uint64_t seed) {
  team_ = team;
  rng_.seed(seed, 0x7275'6c65ULL + uint64_t(team));  // "rule" stream per side
  n_own_ = s.team(team).size;
  n_enemy_ = s.team(other_team(team)).size;
  const int k = std::max(1, s.ew.frequencies);

  // Hop pattern (paper 3.3 (2): enemy radar frequencies vary periodically): one
  // team-wide cyclic sequence, a fresh permutation of 1..K per episode; unit i
  // runs it at phase i. All units hop together every ew.hop_period steps.
  hop_sequence_.resize(size_t(k));
  for (int f = 0; f < k; ++f) hop_sequence_[size_t(f)] = f + 1;
  for (int i = k - 1; i > 0; --i) std::swap(hop_sequence_[size_t(i)], hop_sequence_[rng_.below(uint32_t(i + 1))]);

  if (!models_sized_ || model_.frequencies() != k || !p_.keep_frequency_model) model_.reset(k);
  models_sized_ = true;
  history_.assign(size_t(n_enemy_), EmitterHistory{});
  enemies_.assign(size_t(n_enemy_), EnemyMemory{});
  const TeamParams& et = s.team(other_team(team));
  for (int e = 0; e < n_enemy_; ++e) enemies_[size_t(e)].recon = is_recon_slot(et, e);

  solids_.clear();
  for (const Island& isl : s.islands)
    if (isl.solid) solids_.push_back(island_outline(isl));
  const int obj = s.objective_index();
  has_objective_ = obj >= 0;
  hold_point_ = has_objective_ ? s.islands[size_t(obj)].center : s.map_size * 0.5;
  enemy_spawn_ = s.spawn_center(other_team(team));
  rally_offset_ = {0.0, p_.rally_spread * (2.0 * rng_.uniform_double() - 1.0)};
  advance_speed_ = p_.min_advance_speed + (1.0 - p_.min_advance_speed) * rng_.uniform_double();
  last_event_step_ = -1;
  hop_period_ = std::max(1, s.ew.hop_period);
  ew_enabled_ = s.ew.enabled;

  // Scratch for act(): reserved here so the step never allocates.
  assigner_.reserve(n_own_, n_enemy_);
  for (auto* v : {&assignment_.attack, &assignment_.track}) v->reserve(size_t(n_own_));
  for (auto* v : {&assignment_.shooters, &assignment_.trackers}) v->reserve(size_t(n_enemy_));
  shooters_.assign(size_t(n_own_), AssignShooter{});
  targets_.assign(size_t(n_enemy_), AssignTarget{});
  projected_.assign(size_t(n_enemy_), Vec2{});
}

int RulePolicy::radar_frequency(int unit, int step) const {
  const int k = int(hop_sequence_.size());
  if (k == 0 || !ew_enabled_) return 1;
  return hop_sequence_[size_t((std::max(step, 0) / hop_period_ + unit) % k)];
}

double RulePolicy::enemy_radar_range(const Scenario& s, int enemy) const {
  return enemies_[size_t(enemy)].recon ? s.recon.radar_range : s.fighter.radar_range;
}

void RulePolicy::update_memory(const Scenario& s, const WorldState& w) {
  const int me = team_, en = other_team(team_);
  // Events of the step that produced this state: our kills and hits, and enemy
  // losses (public battle events), so dead enemies are never attacked again.
  if (w.step != last_event_step_) {
    last_event_step_ = w.step;
    for (const Event& ev : w.events) {
      if (ev.type == EventType::Kill && ev.team == me && ev.target >= 0 && ev.target < n_enemy_)
        enemies_[size_t(ev.target)].dead = true;
      if (ev.type == EventType::Destroyed && ev.team == en && ev.unit >= 0 && ev.unit < n_enemy_)
        enemies_[size_t(ev.unit)].dead = true;
      if (ev.type == EventType::Hit && ev.team == me && ev.target >= 0 && ev.target < n_enemy_)
        enemies_[size_t(ev.target)].damage += ev.value;
    }
  }
  const auto& tracks = w.tracks[me];
  const double enemy_speed = s.fighter.max_speed;
  for (int e = 0; e < n_enemy_ && e < int(tracks.size()); ++e) {
    EnemyMemory& m = enemies_[size_t(e)];
    const Track& tr = tracks[size_t(e)];
    if (m.dead) {
      m.known = false;
      continue;
    }
    // Frequency: every sensed value (active or passive) feeds the order-2 model.
    history_[size_t(e)].observe(w.step, tr.radar, model_);
    if (tr.seen) {
      const int obs = tr.last_seen_step >= 0 ? int(tr.last_seen_step) : w.step;
      const Vec2 p{double(tr.x), double(tr.y)};
      if (obs != m.last_seen) {
        // Paper 3.3 (3): heading (velocity) from two consecutive observations.
        const int dt = obs - m.last_seen;
        if (m.known && m.last_seen >= 0 && dt >= 1 && dt <= 3) {
          m.vel = (p - m.pos) * (1.0 / dt);
          m.vel_from_track = false;
        } else {
          const double sp = m.recon ? s.recon.max_speed : enemy_speed;
          m.vel = unit_vec(double(tr.heading)) * sp;
          m.vel_from_track = true;
        }
        m.pos = p;
        m.last_seen = obs;
      }
      m.known = true;
    } else if (m.known && w.step - m.last_seen > p_.memory_steps) {
      m.known = false;
    }
    // Dead-reckoned position estimate now (the track ages while unseen).
    const int age = std::clamp(w.step - m.last_seen, 0, p_.memory_steps);
    projected_[size_t(e)] = m.known ? m.pos + m.vel * double(age) : m.pos;
  }
}

void RulePolicy::act(const Scenario& s, const WorldState& w, int team, std::span<UavAction> out) {
  if (team != team_) team_ = team;
  const int me = team_;
  const int n = std::min<int>(n_own_, int(out.size()));
  update_memory(s, w);

  // --- Attack and tracking assignment (paper 3.3 (1)) -------------------------
  const CombatParams& c = s.combat;
  const double damage = std::max(c.damage, 1e-9);
  const double p_hit = std::clamp(c.hit_probability, 0.05, 1.0);
  for (int i = 0; i < n_own_; ++i) {
    const UavState& u = w.uav(me, i);
    AssignShooter& sh = shooters_[size_t(i)];
    sh.pos = pos_of(u);
    sh.heading = u.heading;
    sh.missiles = u.missiles;
    // Arena::step decrements cooldown before it validates attacks, so an
    // observed cooldown of 1 can already fire (a shot at cooldown > 0 would be
    // a failed attack, paper Table 1: -1).
    sh.cooldown = std::max(0, int(u.cooldown) - 1);
    sh.active = u.alive && u.type == UavType::Fighter;
  }
  const auto& tracks = w.tracks[me];
  const TeamTotals totals = team_totals(w);  // once per step, shared by every unit
  // Capture doctrine (RuleParams::secure_objective): with no enemy fighter left
  // the remaining recon are no target, so the fighters, free of tracks, hold;
  // while we outnumber the enemy its last recon is spared already.
  const bool doctrine = p_.secure_objective && has_objective_;
  const bool securing = doctrine && totals.enemy_fighters == 0;
  const bool spare_last_recon = doctrine && totals.enemy_recon == 1 && totals.enemy_alive < totals.own_alive;
  for (int e = 0; e < n_enemy_; ++e) {
    const EnemyMemory& m = enemies_[size_t(e)];
    AssignTarget& t = targets_[size_t(e)];
    t.pos = projected_[size_t(e)];
    t.known = m.known && !securing && !(spare_last_recon && m.recon);
    const bool in_picture = e < int(tracks.size()) && tracks[size_t(e)].seen;
    t.attackable = t.known && in_picture;
    // Closer enemies threaten more; among equals, fighters (they shoot) first.
    double dmin = 1e300;
    for (int i = 0; i < n_own_; ++i)
      if (w.uav(me, i).alive) dmin = std::min(dmin, length(pos_of(w.uav(me, i)) - t.pos));
    t.priority = -dmin + (m.recon ? 0.0 : 20.0);
    // Shooter cap: enough shots to destroy it this step given HP left and hit chance.
    const double hp_left = std::max(1.0, s.uav(m.recon ? UavType::Recon : UavType::Fighter).hit_points - m.damage);
    const double shots = std::ceil(std::ceil(hp_left / damage) / p_hit - 1e-9);
    t.max_shooters = std::clamp(int(shots), 1, std::max(1, p_.max_shooters_cap));
  }
  AssignParams ap;
  // Attacks are validated on the start-of-step state, i.e. the state we see;
  // the margin only guards float rounding.
  ap.weapon_range = c.weapon_range - 0.5;
  ap.attack_cone = c.attack_cone;
  ap.max_trackers = p_.max_trackers;
  assigner_.assign(shooters_, targets_, ap, assignment_);

  const int next_step = w.step + 1;  // the step these actions act in
  for (int i = 0; i < n; ++i) {
    UavAction& a = out[size_t(i)];
    a = UavAction{};
    const UavState& u = w.uav(me, i);
    if (!u.alive) continue;
    // Radar always on, hopping through the team pattern.
    a.radar = int16_t(radar_frequency(i, next_step));
    if (u.type == UavType::Fighter) {
      const int tgt = assignment_.attack[size_t(i)];
      a.attack = int16_t(tgt >= 0 ? tgt + 1 : 0);
      // Securing, the jammer stays off: a jammed recon goes blind, cannot see
      // (and so cannot keep clear of) our fighters and blunders into the zone.
      if (s.ew.enabled && !securing) choose_jammer(s, w, i, a);
    }
    double speed = u.speed;
    const Vec2 want = movement(s, w, totals, i, &speed);
    const double heading = length(want) > 1e-9 ? std::atan2(want.y, want.x) : double(u.heading);
    steer(u, heading, speed, steering_limits(s, u.type), a);
  }
  for (int i = n; i < int(out.size()); ++i) out[size_t(i)] = UavAction{};
}

void RulePolicy::choose_jammer(const Scenario& s, const WorldState& w, int unit,
                               UavAction& a) const {
  // Paper 3.3 (2), with the jamming rules of sim/world/electronic_warfare.h: predict
  // each enemy radar's frequency at the step the jam acts; spot-jam the
  // frequency with the largest expected range cut, or barrage when that is
  // worth more. Spot on f cuts a radar on f to
  // spot_factor; barrage cuts every radar in the sector to barrage_factor, so
  // with probability p of a right guess spot pays when p (1 - spot) > 1 - barrage.
  const UavState& u = w.uav(team_, unit);
  const Vec2 me = pos_of(u);
  const int k = std::max(1, s.ew.frequencies);
  const int next_step = w.step + 1;
  const auto& tracks = w.tracks[team_];
  double barrage_value = 0;
  // Expected spot value per frequency, accumulated without allocation.
  double spot_value[64] = {};
  const int kk = std::min(k, 64);
  bool any = false;
  for (int e = 0; e < n_enemy_ && e < int(tracks.size()); ++e) {
    const EnemyMemory& m = enemies_[size_t(e)];
    if (m.dead) continue;
    const EmitterHistory& h = history_[size_t(e)];
    if (h.current() == 0 || w.step - h.last_observed_step() > 2) continue;  // radar not sensed lately
    double weight = 0;
    if (m.known && w.step - m.last_seen <= 3) {
      const Vec2 d = projected_[size_t(e)] - me;
      if (length(d) > s.ew.jam_range) continue;
      if (std::abs(wrap_angle(std::atan2(d.y, d.x) - double(u.heading))) > s.ew.jam_sector) continue;
      weight = 1.0;
    } else if (tracks[size_t(e)].passive && tracks[size_t(e)].passive_unit == unit) {
      // Bearing only: in the sector, distance unknown (passive range > jam range).
      if (std::abs(wrap_angle(double(tracks[size_t(e)].passive_bearing) - double(u.heading))) >
          s.ew.jam_sector)
        continue;
      weight = std::min(1.0, s.ew.jam_range / std::max(s.ew.passive_range, 1.0));
    } else {
      continue;
    }
    any = true;
    barrage_value += weight * (1.0 - s.ew.barrage_factor);
    const FrequencyPrediction pr = h.predict_at(next_step, model_);
    if (pr.frequency >= 1 && pr.frequency <= kk)
      spot_value[pr.frequency - 1] += weight * pr.probability * (1.0 - s.ew.spot_factor);
  }
  if (!any) {
    a.jammer = 0;
    return;
  }
  int best_f = 0;
  double best = barrage_value;
  for (int f = 0; f < kk; ++f)
    if (spot_value[f] > best + 1e-12) {
      best = spot_value[f];
      best_f = f + 1;
    }
  a.jammer = int16_t(best_f > 0 ? best_f : k + 1);
}

RulePolicy::TeamTotals RulePolicy::team_totals(const WorldState& w) const {
  TeamTotals t;
  Vec2 sum{0, 0};
  for (int i = 0; i < n_own_; ++i) {
    const UavState& o = w.uav(team_, i);
    if (!o.alive) continue;
    ++t.own_alive;
    if (o.type == UavType::Recon) {
      ++t.own_recon_alive;
    } else {
      sum = sum + pos_of(o);
      ++t.fighters;
      t.armed += o.missiles > 0;
    }
  }
  if (t.fighters > 0) t.fighter_centroid = sum * (1.0 / t.fighters);
  for (int e = 0; e < n_enemy_; ++e) {
    const EnemyMemory& m = enemies_[size_t(e)];
    if (!m.dead) ++t.enemy_alive;
    if (m.known) ++t.enemy_known;
    t.enemy_fighters += !m.dead && !m.recon;
    t.enemy_recon += !m.dead && m.recon;
  }
  return t;
}

Vec2 RulePolicy::movement(const Scenario& s, const WorldState& w, const TeamTotals& tt, int unit,
                          double* speed) const {
  const int me = team_;
  const UavState& u = w.uav(me, unit);
  const Vec2 pos = pos_of(u);
  const bool fighter = u.type == UavType::Fighter;
  const double own_radar = s.uav(u.type).radar_range;
  const double max_speed = s.uav(u.type).max_speed;
  *speed = max_speed;

  const int own_recon_alive = tt.own_recon_alive, own_alive = tt.own_alive;
  const int nf = tt.fighters;
  const Vec2 fighter_centroid = nf > 0 ? tt.fighter_centroid : pos;
  const int enemy_alive = tt.enemy_alive, enemy_known = tt.enemy_known;
  const int armed = tt.armed, enemy_fighters = tt.enemy_fighters;
  // The enemy is weakened: everything not busy goes to hold the island. So it
  // does when no fighter of ours can fight any more (only capture can win) or
  // when no enemy fighter is left (their recon cannot shoot).
  const bool weakened = enemy_alive * 2 <= own_alive || enemy_alive <= 1;
  const bool must_hold = armed == 0 || enemy_fighters == 0;

  // Ring keeping around a point: approach outside `radius`, orbit on it.
  auto ring = [&](Vec2 center, double radius) {
    const Vec2 d = center - pos;
    const double dist = length(d);
    if (dist < 1e-9) return unit_vec(u.heading);
    const Vec2 radial = d * (1.0 / dist);
    const double r = std::clamp((dist - radius) / 20.0, -1.0, 1.0);
    Vec2 tangent{-radial.y, radial.x};
    const double along = dot(tangent, unit_vec(u.heading));
    // Orbit the way we already turn; a dead tie goes by map y (mirror-symmetric).
    if (along < -1e-9 || (std::abs(along) <= 1e-9 && tangent.y < 0)) tangent = tangent * -1.0;
    return normalized(radial * r + tangent * (1.0 - std::abs(r)));
  };
  // Before contact the fighters rally on the mixed-strategy point beside the
  // island and advance at the mixed-strategy speed.
  auto rally = [&]() {
    const double dist = length(hold_point_ - pos);
    if (enemy_known > 0 || dist < 120) return Vec2{0, 0};
    *speed = max_speed * advance_speed_;
    return normalized(hold_point_ + rally_offset_ - pos);
  };
  auto hold = [&]() {
    const Vec2 r = rally();
    if (length(r) > 0) return r;
    // Orbit tightly inside the objective zone: a UAV cannot hover (min speed).
    const double dist = length(hold_point_ - pos);
    if (dist < 40) *speed = s.uav(u.type).min_speed + 1.0;
    return ring(hold_point_, 12.0);
  };

  Vec2 want{0, 0};
  int focus = -1;  // enemy we must not flee from (our own target)
  if (fighter) {
    const int t = assignment_.track[size_t(unit)];
    if (u.missiles <= 0 || t < 0) {
      want = hold();
    } else {
      focus = t;
      const Vec2 ep = projected_[size_t(t)] + enemies_[size_t(t)].vel * 2.0;  // lead 2 steps
      // In the team picture: stand off just outside the enemy's radar and shoot
      // on the picture; otherwise close in until our own radar sees it.
      const double standoff = targets_[size_t(t)].attackable
                                  ? std::min(enemy_radar_range(s, t) + p_.standoff_margin,
                                             s.combat.weapon_range - 2 * max_speed)
                                  : 0.7 * own_radar;
      want = ring(ep, standoff);
    }
  } else {
    // Recon guidance (paper 3.3 (1): "the radar range of the reconnaissance unit
    // is expanded to guide the unit"): watch the enemy fighter nearest to our
    // fighters from just outside its radar; the two recon take different ones.
    int recon_rank = 0;
    for (int i = 0; i < unit; ++i)
      if (w.uav(me, i).alive && w.uav(me, i).type == UavType::Recon) ++recon_rank;
    int best = -1, second = -1;
    double bd = 1e300, sd = 1e300;
    for (int e = 0; e < n_enemy_; ++e) {
      const EnemyMemory& m = enemies_[size_t(e)];
      if (!m.known) continue;
      const double d = length(projected_[size_t(e)] - fighter_centroid) + (m.recon ? 60.0 : 0.0);
      if (d < bd) {
        second = best;
        sd = bd;
        best = e;
        bd = d;
      } else if (d < sd) {
        second = e;
        sd = d;
      }
    }
    const int pick = (recon_rank % 2 == 1 && second >= 0) ? second : best;
    if (must_hold || (weakened && enemy_known == 0)) {
      want = hold();
    } else if (pick >= 0) {
      const double standoff = std::min(enemy_radar_range(s, pick) + p_.standoff_margin, own_radar - 8.0);
      want = ring(projected_[size_t(pick)], standoff);
    } else {
      // Nothing known: sweep ahead of the fighter screen toward the enemy side,
      // spread across the axis so the two radars cover a wider front.
      const Vec2 axis = normalized((enemy_spawn_ - fighter_centroid));
      // The side is picked by map y, not by turning left of the axis, so both
      // teams' recon behave as mirror images (the spawns are mirrored, paper 4.3).
      Vec2 side{-axis.y, axis.x};
      if (side.y < 0 || (side.y == 0 && side.x < 0)) side = side * -1.0;
      const double lateral = (recon_rank % 2 == 0 ? 1.0 : -1.0) * p_.recon_spread;
      Vec2 goal = fighter_centroid + axis * p_.recon_lead + side * lateral;
      goal.x = std::clamp(goal.x, p_.edge_margin, s.map_size.x - p_.edge_margin);
      goal.y = std::clamp(goal.y, p_.edge_margin, s.map_size.y - p_.edge_margin);
      want = normalized(goal - pos);
      if (length(goal - pos) < 15) want = ring(goal, 10.0);
      if (nf == 0) want = hold();
    }
  }

  // --- Evasion (paper 3.3 (3)) -------------------------------------------------
  // Project every fresh enemy track and our own flight `evade_lookahead` steps
  // ahead; an enemy whose radar would cover us is a threat (it can only shoot
  // what its side sees). Fighters ready to fire do not flee from their own target.
  const bool ready = fighter && u.missiles > 0 && u.cooldown <= 2;
  const Vec2 me3 = pos + unit_vec(u.heading) * (double(u.speed) * p_.evade_lookahead);
  Vec2 away{0, 0};
  bool threatened = false;
  for (int e = 0; e < n_enemy_; ++e) {
    const EnemyMemory& m = enemies_[size_t(e)];
    if (!m.known || w.step - m.last_seen > 5) continue;
    if (m.recon && (fighter || enemy_fighters == 0)) continue;  // recon cannot shoot; its sight
                                                                 // matters only to their fighters
    if (e == focus && ready && !targets_[size_t(e)].attackable) continue;  // pressing the attack
    if (ready && own_recon_alive == 0) continue;  // no picture without our own radar: engage
    const double range = enemy_radar_range(s, e) + p_.evade_margin;
    const Vec2 e_now = projected_[size_t(e)];
    const Vec2 e3 = e_now + m.vel * double(p_.evade_lookahead);
    const double d = std::min(length(me3 - e3), length(pos - e_now));
    if (d >= range) continue;
    threatened = true;
    away = away + normalized(pos - e_now) * (1.0 + (range - d) / range);
  }
  if (threatened) {
    want = normalized(away * 2.0 + want * 0.3);
    *speed = max_speed;
  }

  // --- Map wall and solid terrain ----------------------------------------------
  const Vec2 edge = edge_repulsion(pos, s.map_size, p_.edge_margin);
  const Vec2 terrain = terrain_repulsion(pos + unit_vec(u.heading) * 10.0, solids_, p_.terrain_margin);
  Vec2 total = want + edge * 2.5 + terrain * 3.0;
  if (length(total) < 1e-6) total = want;
  return normalized(total);
}

}  // namespace skyisle::sim
