// sim/policy/target_assignment.h — the attack and tracking allocation of the rule-based
// expert (paper 3.3 (1)), on plain data so it can be tested without an arena:
//  * enemies within attack range are all attacked if possible, each by at most
//    `max_shooters` fighters per step ("to conserve resources, limit the number
//    of our attacking units when attacking the same enemy unit");
//  * every other known enemy gets a tracker, "the nearest available attack
//    unit", with at most `max_trackers` trackers per enemy.
#pragma once
#include <span>
#include <vector>

#include "sim/world/types.h"

namespace skyisle::sim {

struct AssignShooter {
  Vec2 pos;
  double heading = 0;
  int missiles = 0;
  int cooldown = 0;
  bool active = false;        // alive fighter under our control
};

struct AssignTarget {
  Vec2 pos;                   // best estimate of the enemy's position
  bool known = false;         // alive and in our memory (may be stale)
  bool attackable = false;    // in the team picture now, so an attack can be valid
  double priority = 0;        // higher first among equally constrained targets
  int max_shooters = 1;       // shots needed this step (HP left / damage, hit chance)
};

struct AssignParams {
  double weapon_range = 150;  // effective range used for shots (caller subtracts margins)
  double attack_cone = kPi;   // half-angle around the shooter's heading
  int max_trackers = 2;       // cap on trackers per enemy
};

struct Assignment {
  std::vector<int> attack;    // per shooter: target index fired at this step, -1 none
  std::vector<int> track;     // per shooter: target index to pursue, -1 free
  std::vector<int> shooters;  // per target: shooters firing this step
  std::vector<int> trackers;  // per target: trackers assigned
};

// Reserves every buffer for the given sizes so assign_targets never allocates.
class TargetAssigner {
 public:
  void reserve(int shooters, int targets);
  // Fills `out` (sized by reserve). A shooter fires only with a missile left,
  // no cooldown, the target within weapon_range and attack_cone.
  // Shooters that fire keep their target as their tracked target.
  void assign(std::span<const AssignShooter> shooters, std::span<const AssignTarget> targets,
              const AssignParams& p, Assignment& out);

 private:
  std::vector<int> order_;        // target processing order
  std::vector<int> candidates_;   // per target: number of possible shooters
  std::vector<int> pick_;         // scratch list of shooters for one target
};

// Can `s` shoot `t` now under `p` (missile, cooldown, range, cone)?
bool can_fire(const AssignShooter& s, Vec2 target, const AssignParams& p);

}  // namespace skyisle::sim
