// sim/policy/target_assignment.cpp — attack and tracking allocation (paper 3.3 (1)).
#include "sim/policy/target_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skyisle::sim {

bool can_fire(const AssignShooter& s, Vec2 target, const AssignParams& p) {
  if (!s.active || s.missiles <= 0 || s.cooldown > 0) return false;  // else a failed attack (-1)
  // The attack envelope of sim/world/combat.h (attack_envelope), tested on the distance
  // instead of its square and with a 1e-9 u co-location tolerance: at the range's
  // edge the two forms round differently, and the rule policy's choices must stay
  // bit for bit what they were.
  const Vec2 d = target - s.pos;
  const double dist = length(d);
  if (dist > p.weapon_range) return false;
  if (dist < 1e-9) return true;
  return std::abs(wrap_angle(std::atan2(d.y, d.x) - s.heading)) <= p.attack_cone;
}

void TargetAssigner::reserve(int shooters, int targets) {
  order_.reserve(size_t(targets));
  candidates_.reserve(size_t(targets));
  pick_.reserve(size_t(shooters));
}

void TargetAssigner::assign(std::span<const AssignShooter> shooters,
                            std::span<const AssignTarget> targets, const AssignParams& p,
                            Assignment& out) {
  const int ns = int(shooters.size());
  const int nt = int(targets.size());
  out.attack.assign(size_t(ns), -1);
  out.track.assign(size_t(ns), -1);
  out.shooters.assign(size_t(nt), 0);
  out.trackers.assign(size_t(nt), 0);

  // --- Attack: every attackable target, most constrained first -------------
  // Processing targets with the fewest possible shooters first lets "attack all
  // enemy units within our attack range if possible" succeed where a plain
  // priority order would spend the only shooter of one target on another.
  candidates_.assign(size_t(nt), 0);
  order_.clear();
  for (int t = 0; t < nt; ++t) {
    if (!targets[size_t(t)].known || !targets[size_t(t)].attackable) continue;
    for (int s = 0; s < ns; ++s)
      if (can_fire(shooters[size_t(s)], targets[size_t(t)].pos, p)) ++candidates_[size_t(t)];
    if (candidates_[size_t(t)] > 0) order_.push_back(t);
  }
  // std::sort with the index as the last key: a total, deterministic order
  // (std::stable_sort would allocate a temporary buffer in the step).
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    if (candidates_[size_t(a)] != candidates_[size_t(b)])
      return candidates_[size_t(a)] < candidates_[size_t(b)];
    if (targets[size_t(a)].priority != targets[size_t(b)].priority)
      return targets[size_t(a)].priority > targets[size_t(b)].priority;
    return a < b;
  });
  for (int t : order_) {
    const AssignTarget& tg = targets[size_t(t)];
    pick_.clear();
    for (int s = 0; s < ns; ++s)
      if (out.attack[size_t(s)] < 0 && can_fire(shooters[size_t(s)], tg.pos, p)) pick_.push_back(s);
    // Missile reserve: the fighter with the most missiles shoots first (then the
    // nearest), so missiles are spread and every fighter stays armed longest.
    std::sort(pick_.begin(), pick_.end(), [&](int a, int b) {
      const AssignShooter& sa = shooters[size_t(a)];
      const AssignShooter& sb = shooters[size_t(b)];
      if (sa.missiles != sb.missiles) return sa.missiles > sb.missiles;
      const double da = length(sa.pos - tg.pos), db = length(sb.pos - tg.pos);
      if (da != db) return da < db;
      return a < b;
    });
    const int cap = std::max(1, tg.max_shooters);
    for (int i = 0; i < int(pick_.size()) && i < cap; ++i) {
      out.attack[size_t(pick_[size_t(i)])] = t;
      out.track[size_t(pick_[size_t(i)])] = t;
      ++out.shooters[size_t(t)];
    }
  }

  // --- Tracking: nearest available fighter per unshot enemy, capped ----------
  // Round 1 gives every enemy one tracker before round 2 adds second ones, so a
  // cluster of enemies near one fighter cannot starve a lone enemy of a tracker.
  for (int round = 1; round <= std::max(1, p.max_trackers); ++round) {
    for (;;) {
      double best = std::numeric_limits<double>::infinity();
      int bs = -1, bt = -1;
      for (int t = 0; t < nt; ++t) {
        const AssignTarget& tg = targets[size_t(t)];
        if (!tg.known || out.shooters[size_t(t)] > 0 || out.trackers[size_t(t)] >= round) continue;
        for (int s = 0; s < ns; ++s) {
          const AssignShooter& sh = shooters[size_t(s)];
          if (!sh.active || sh.missiles <= 0 || out.track[size_t(s)] >= 0) continue;
          const double d = length(sh.pos - tg.pos);
          if (d < best) {
            best = d;
            bs = s;
            bt = t;
          }
        }
      }
      if (bs < 0) break;
      out.track[size_t(bs)] = bt;
      ++out.trackers[size_t(bt)];
    }
  }
}

}  // namespace skyisle::sim
