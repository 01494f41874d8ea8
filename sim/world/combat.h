// sim/world/combat.h — attack validity and hit chance (paper Table 4;
// parameters: `combat` in docs/scenario-reference.md).
#pragma once
#include <cmath>
#include <cstdint>

#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

// Why an attack action is or is not a valid shot. Values are stored in the
// InvalidAttack event's `value` field so a recording can say why.
enum class AttackCheck : uint8_t {
  Valid = 0,
  None,          // attack 0, or the unit cannot attack (dead, recon): no event
  BadSlot,       // attack names no enemy slot (> N)
  TargetDead,
  NotInPicture,  // the team's track picture does not hold the target
  OutOfRange,    // beyond weapon_range
  OutOfCone,     // outside attack_cone of the heading
  NoMissiles,
  Cooldown,
};

// Where a target lies relative to an attacker's weapon envelope.
enum class Envelope : uint8_t { Inside, OutOfRange, OutOfCone };

// The attack envelope (paper 3.3 (1) "within attack range", parameters of paper
// Table 4; README "Sensing, electronic warfare, combat, capture"): a target is
// attackable when it is within weapon_range of the attacker and its bearing is
// within attack_cone of the attacker's heading. (dx, dy) is target minus
// attacker. A cone of pi or more is all-round, and a target at the attacker's
// own position is in the cone. Range is tested first, on the squared distance.
inline Envelope attack_envelope(double dx, double dy, double heading, double weapon_range, double attack_cone) {
  const double d2 = dx * dx + dy * dy;
  if (d2 > weapon_range * weapon_range) return Envelope::OutOfRange;
  if (attack_cone < kPi && d2 > 0.0) {
    const double off = wrap_angle(std::atan2(dy, dx) - heading);
    if (std::abs(off) > attack_cone) return Envelope::OutOfCone;
  }
  return Envelope::Inside;
}

// attack: the action value (0 none, 1..N enemy slot n-1). target/track: the
// enemy slot's true state and the team's track of it (null when BadSlot).
// Range and cone use true positions (physics); knowledge comes from the picture.
AttackCheck check_attack(const UavState& attacker, int attack, int enemy_count,
                         const UavState* target, const Track* track, const CombatParams& c);

// p = hit_probability * exp(-(aim_bias - 1) * d / weapon_range), in [0, 1].
// aim_bias = 1 (paper Table 3) gives no range falloff.
double hit_chance(double distance, const CombatParams& c);

}  // namespace skyisle::sim
