// sim/world/combat.cpp — see combat.h.
#include "sim/world/combat.h"

#include <algorithm>
#include <cmath>

namespace skyisle::sim {

AttackCheck check_attack(const UavState& attacker, int attack, int enemy_count,
                         const UavState* target, const Track* track, const CombatParams& c) {
  if (attack == 0 || !attacker.alive || attacker.type != UavType::Fighter) return AttackCheck::None;
  if (attack < 0 || attack > enemy_count || target == nullptr || track == nullptr)
    return AttackCheck::BadSlot;
  if (!target->alive) return AttackCheck::TargetDead;
  if (!track->seen) return AttackCheck::NotInPicture;
  const double dx = double(target->x) - attacker.x;
  const double dy = double(target->y) - attacker.y;
  switch (attack_envelope(dx, dy, double(attacker.heading), c.weapon_range, c.attack_cone)) {
    case Envelope::OutOfRange: return AttackCheck::OutOfRange;
    case Envelope::OutOfCone: return AttackCheck::OutOfCone;
    case Envelope::Inside: break;
  }
  if (attacker.missiles <= 0) return AttackCheck::NoMissiles;
  if (attacker.cooldown > 0) return AttackCheck::Cooldown;
  return AttackCheck::Valid;
}

double hit_chance(double distance, const CombatParams& c) {
  const double p = c.hit_probability * std::exp(-(c.aim_bias - 1.0) * distance / c.weapon_range);
  return std::clamp(p, 0.0, 1.0);
}

}  // namespace skyisle::sim
