// tests/sim/test_policy_assignment.cpp — attack and tracking allocation of the
// rule-based expert (paper 3.3 (1)) on hand-made shooters and targets.
#include <gtest/gtest.h>

#include <vector>

#include "sim/policy/target_assignment.h"

namespace skyisle::sim {
namespace {

AssignShooter fighter(double x, double y, int missiles = 4, int cooldown = 0) {
  AssignShooter s;
  s.pos = {x, y};
  s.heading = 0;
  s.missiles = missiles;
  s.cooldown = cooldown;
  s.active = true;
  return s;
}
AssignTarget enemy(double x, double y, bool attackable, int max_shooters = 1) {
  AssignTarget t;
  t.pos = {x, y};
  t.known = true;
  t.attackable = attackable;
  t.max_shooters = max_shooters;
  return t;
}

struct Fixture {
  TargetAssigner assigner;
  Assignment out;
  AssignParams p;
  void run(const std::vector<AssignShooter>& s, const std::vector<AssignTarget>& t) {
    assigner.reserve(int(s.size()), int(t.size()));
    assigner.assign(s, t, p, out);
  }
};

TEST(TargetAssignment, EveryEnemyInRangeAttackedOnceWithCapOne) {
  Fixture f;
  f.run({fighter(0, 0), fighter(0, 10), fighter(0, 20)},
        {enemy(100, 0, true), enemy(100, 30, true)});
  EXPECT_EQ(f.out.shooters[0], 1);
  EXPECT_EQ(f.out.shooters[1], 1);
  int firing = 0;
  for (int a : f.out.attack) firing += a >= 0;
  EXPECT_EQ(firing, 2);  // the cap keeps the third missile
}

TEST(TargetAssignment, ShooterCapFollowsShotsNeeded) {
  Fixture f;
  f.run({fighter(0, 0), fighter(0, 10), fighter(0, 20)}, {enemy(100, 0, true, 2)});
  EXPECT_EQ(f.out.shooters[0], 2);
}

TEST(TargetAssignment, MostConstrainedTargetServedFirst) {
  // Fighter 0 reaches both targets, fighter 1 only target 1 (target 0 is 160 away).
  Fixture f;
  f.run({fighter(0, 0), fighter(-60, 0)}, {enemy(100, 0, true), enemy(40, 0, true)});
  EXPECT_EQ(f.out.attack[1], 1);
  EXPECT_EQ(f.out.attack[0], 0);
}

TEST(TargetAssignment, NoShotWithoutMissileCooldownPictureOrRange) {
  Fixture f;
  f.run({fighter(0, 0, 0, 0), fighter(0, 0, 4, 2)}, {enemy(50, 0, true)});
  EXPECT_EQ(f.out.attack[0], -1);  // no missiles
  EXPECT_EQ(f.out.attack[1], -1);  // cooldown
  f.run({fighter(0, 0)}, {enemy(50, 0, false)});
  EXPECT_EQ(f.out.attack[0], -1);  // not in the team picture
  EXPECT_EQ(f.out.track[0], 0);    // ... but tracked
  f.run({fighter(0, 0)}, {enemy(150.5, 0, true)});
  EXPECT_EQ(f.out.attack[0], -1);  // beyond weapon range 150
  f.p.attack_cone = 0.5;
  f.run({fighter(0, 0)}, {enemy(-50, 0, true)});
  EXPECT_EQ(f.out.attack[0], -1);  // behind, outside a 0.5 rad cone
}

TEST(TargetAssignment, MissileReserveSpreadsShots) {
  Fixture f;
  f.run({fighter(0, 0, 1), fighter(0, 40, 4)}, {enemy(60, 0, true)});
  EXPECT_EQ(f.out.attack[1], 0);   // the fighter with 4 missiles fires
  EXPECT_EQ(f.out.attack[0], -1);  // the last missile is kept
}

TEST(TargetAssignment, TrackersAreNearestFreeFightersCappedPerEnemy) {
  Fixture f;
  f.p.max_trackers = 2;
  f.run({fighter(0, 0), fighter(10, 0), fighter(20, 0), fighter(30, 0), fighter(40, 0)},
        {enemy(300, 0, false)});
  EXPECT_EQ(f.out.trackers[0], 2);
  EXPECT_EQ(f.out.track[4], 0);  // nearest (x = 40, 260 away)
  EXPECT_EQ(f.out.track[3], 0);
  EXPECT_EQ(f.out.track[0], -1);
  EXPECT_EQ(f.out.track[1], -1);
  EXPECT_EQ(f.out.track[2], -1);
}

TEST(TargetAssignment, EveryEnemyGetsATrackerBeforeAnyGetsTwo) {
  Fixture f;
  // All three fighters are nearer to enemy 0, yet enemy 1 gets one of them.
  f.run({fighter(0, 0), fighter(0, 10), fighter(0, 20)},
        {enemy(200, 0, false), enemy(-300, 0, false)});
  EXPECT_EQ(f.out.trackers[0], 2);
  EXPECT_EQ(f.out.trackers[1], 1);
}

TEST(TargetAssignment, UnarmedAndInactiveFightersNeverAssigned) {
  Fixture f;
  AssignShooter dead = fighter(0, 0);
  dead.active = false;
  f.run({dead, fighter(0, 0, 0)}, {enemy(300, 0, false)});
  EXPECT_EQ(f.out.track[0], -1);
  EXPECT_EQ(f.out.track[1], -1);
  EXPECT_EQ(f.out.trackers[0], 0);
}

}  // namespace
}  // namespace skyisle::sim
