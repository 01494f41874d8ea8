// sim/combat.h — attack validity and hit chance (paper Table 4;
// parameters: `combat` in docs/scenario-reference.md).
#pragma once
#include "sim/scenario.h"
#include "sim/world.h"

namespace skyisle::sim {

// Why an attack action is or is not a valid shot. Values are stored in the
// InvalidAttack event's `value` field so a replay can say why.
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

// attack: the action value (0 none, 1..N enemy slot n-1). target/track: the
// enemy slot's true state and the team's track of it (null when BadSlot).
// Range and cone use true positions (physics); knowledge comes from the picture.
AttackCheck check_attack(const UavState& attacker, int attack, int enemy_count,
                         const UavState* target, const Track* track, const CombatParams& c);

// p = hit_probability * exp(-(aim_bias - 1) * d / weapon_range), in [0, 1].
// aim_bias = 1 (paper Table 3) gives no range falloff.
double hit_chance(double distance, const CombatParams& c);

}  // namespace skyisle::sim
