// tests/sim/test_scenario.cpp — scenario defaults and semantic validation (docs/scenario-reference.md).
#include <gtest/gtest.h>

#include <functional>

#include "sim/scenario/scenario.h"

namespace skyisle::sim {
namespace {

Scenario one_island() {
  Scenario s;
  Island is;
  is.shape = IslandShape::Rectangle;
  is.objective = true;
  s.islands.push_back(is);
  return s;
}

bool has_path(const std::vector<Problem>& ps, const std::string& path, const std::string& needle = "") {
  for (const auto& p : ps)
    if (p.path == path && p.message.find(needle) != std::string::npos) return true;
  return false;
}

std::string dump(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps) s += format_problem("x", p) + "\n";
  return s;
}

TEST(Scenario, SpawnCentresMirrorAcrossTheMap) {
  Scenario s;
  EXPECT_EQ(s.spawn_center(0), (Vec2{100.0, 250.0}));
  EXPECT_EQ(s.spawn_center(1), (Vec2{700.0, 250.0}));
  s.map_size = {1600.0, 1000.0};
  EXPECT_EQ(s.spawn_center(0), (Vec2{200.0, 500.0}));
  EXPECT_EQ(s.spawn_center(1), (Vec2{1400.0, 500.0}));
  s.blue.spawn_center = Vec2{1000.0, 100.0};
  EXPECT_EQ(s.spawn_center(1), (Vec2{1000.0, 100.0}));
  EXPECT_EQ(s.spawn_center(0), (Vec2{200.0, 500.0}));
}

TEST(Scenario, ObjectiveIndexIsFirstFlaggedIsland) {
  Scenario s;
  EXPECT_EQ(s.objective_index(), -1);
  s.islands.resize(3);
  EXPECT_EQ(s.objective_index(), -1);
  s.islands[2].objective = true;
  EXPECT_EQ(s.objective_index(), 2);
}

TEST(Scenario, DefaultsMatchThePaperTables) {
  Scenario s;
  EXPECT_EQ(s.map_size, (Vec2{800.0, 500.0}));
  EXPECT_EQ(s.max_steps, 13000);
  EXPECT_DOUBLE_EQ(s.fighter.radar_range, 70.0);
  EXPECT_DOUBLE_EQ(s.recon.radar_range, 100.0);
  EXPECT_DOUBLE_EQ(s.fighter.max_turn, 0.26);
  EXPECT_DOUBLE_EQ(s.combat.weapon_range, 150.0);
  EXPECT_EQ(s.red.recon, 2);
  EXPECT_EQ(s.ew.frequencies, 10);
}

TEST(Scenario, DefaultScenarioWithAnIslandIsValid) {
  auto ps = validate_scenario(one_island());
  EXPECT_TRUE(ps.empty()) << dump(ps);
  Scenario none;  // no islands at all: a pure dogfight is allowed
  EXPECT_TRUE(validate_scenario(none).empty());
}

struct Rule {
  const char* path;
  const char* needle;
  std::function<void(Scenario&)> break_it;
};

TEST(Scenario, EverySemanticRuleNamesItsPath) {
  const std::vector<Rule> rules = {
      {"map.width", "must be in [50, 20000], got 0", [](Scenario& s) { s.map_size.x = 0; }},
      {"map.height", "[50, 20000], got -5", [](Scenario& s) { s.map_size.y = -5; }},
      {"max_steps", "1..1000000, got 0", [](Scenario& s) { s.max_steps = 0; }},
      {"teams.red.size", "1..200, got 0", [](Scenario& s) { s.red.size = 0; }},
      {"teams.blue.size", "1..200, got 201", [](Scenario& s) { s.blue.size = 201; }},
      {"teams.red.recon", "1..200, got 0", [](Scenario& s) { s.red.recon = 0; }},
      {"teams.blue.recon", "<= size (3), got 4", [](Scenario& s) { s.blue.size = 3, s.blue.recon = 4; }},
      {"teams.red.spawn_radius", "[0, 1000], got -1", [](Scenario& s) { s.red.spawn_radius = -1; }},
      {"teams.red.spacing", "(0, 1000], got 0", [](Scenario& s) { s.red.spacing = 0; }},
      {"teams.blue.policy", "empty", [](Scenario& s) { s.blue.policy.clear(); }},
      {"teams.red.spawn_center", "[0, 20000], got [-10, 10]", [](Scenario& s) { s.red.spawn_center = Vec2{-10, 10}; }},
      {"teams.red.spawn_center", "outside the map", [](Scenario& s) { s.red.spawn_center = Vec2{900, 10}; }},
      {"uav.fighter.max_speed", "(0, 20], got 0", [](Scenario& s) { s.fighter.max_speed = 0; }},
      {"uav.recon.min_speed", "<= max_speed (6)", [](Scenario& s) { s.recon.min_speed = 7; }},
      {"uav.fighter.hit_points", "(0, 1000000], got -1", [](Scenario& s) { s.fighter.hit_points = -1; }},
      {"uav.recon.max_turn_deg", "degrees, got 0", [](Scenario& s) { s.recon.max_turn = 0; }},
      {"uav.recon.radar_range", "must be in (0, 30000], got -100", [](Scenario& s) { s.recon.radar_range = -100; }},
      {"flight.max_roll_deg", "(0, 89] degrees, got 90", [](Scenario& s) { s.flight.max_roll = deg_to_rad(90.0); }},
      {"flight.max_roll_rate_deg", "degrees", [](Scenario& s) { s.flight.max_roll_rate = -0.1; }},
      {"flight.max_accel", "(0, 20], got 0", [](Scenario& s) { s.flight.max_accel = 0; }},
      {"combat.damage", "(0, 1000000], got 0", [](Scenario& s) { s.combat.damage = 0; }},
      {"combat.weapon_range", "(0, 30000], got -1", [](Scenario& s) { s.combat.weapon_range = -1; }},
      {"combat.attack_cone_deg", "degrees", [](Scenario& s) { s.combat.attack_cone = 4.0; }},
      {"combat.hit_probability", "[0, 1], got 1.5", [](Scenario& s) { s.combat.hit_probability = 1.5; }},
      {"combat.hit_probability", "[0, 1], got -0.1", [](Scenario& s) { s.combat.hit_probability = -0.1; }},
      {"combat.aim_bias", "[1, 100], got 0.5", [](Scenario& s) { s.combat.aim_bias = 0.5; }},
      {"combat.missiles", "0..1000, got -1", [](Scenario& s) { s.combat.missiles = -1; }},
      {"combat.cooldown_steps", "0..10000, got -2", [](Scenario& s) { s.combat.cooldown_steps = -2; }},
      {"combat.missile_delay_steps", "0..10000, got -1", [](Scenario& s) { s.combat.missile_delay_steps = -1; }},
      {"ew.frequencies", "1..64, got 0", [](Scenario& s) { s.ew.frequencies = 0; }},
      {"ew.frequencies", "1..64, got 65", [](Scenario& s) { s.ew.frequencies = 65; }},
      {"ew.jam_range", "[0, 30000], got -1", [](Scenario& s) { s.ew.jam_range = -1; }},
      {"ew.jam_sector_deg", "degrees", [](Scenario& s) { s.ew.jam_sector = 0; }},
      {"ew.barrage_factor", "[0, 1]", [](Scenario& s) { s.ew.barrage_factor = 1.2; }},
      {"ew.spot_factor", "<= barrage_factor", [](Scenario& s) { s.ew.spot_factor = 0.9; }},
      {"ew.passive_range", "[0, 30000], got -3", [](Scenario& s) { s.ew.passive_range = -3; }},
      {"ew.hop_period", "1..100000, got 0", [](Scenario& s) { s.ew.hop_period = 0; }},
      {"sensing.fighter_radar_cone_deg", "degrees", [](Scenario& s) { s.sensing.fighter_radar_cone = 0; }},
      {"sensing.position_noise", "[0, 1000], got -1", [](Scenario& s) { s.sensing.position_noise = -1; }},
      {"sensing.bearing_noise_deg", "[0, 180] degrees, got -10", [](Scenario& s) { s.sensing.bearing_noise = deg_to_rad(-10.0); }},
      {"sensing.comm_delay_steps", "0..1000", [](Scenario& s) { s.sensing.comm_delay_steps = -1; }},
      {"capture.capture_steps", "1..1000000, got 0", [](Scenario& s) { s.capture.capture_steps = 0; }},
      {"capture.decay_steps", "1..1000000, got 0", [](Scenario& s) { s.capture.decay_steps = 0; }},
      {"rewards.kill", "finite", [](Scenario& s) { s.rewards.kill = std::nan(""); }},
      {"islands[0].quasi", "[0, 0.3], got 0.31", [](Scenario& s) { s.islands[0].quasi = 0.31; }},
      {"islands[0].size", "(0, 20000], got [0, 10]", [](Scenario& s) { s.islands[0].size = {0, 10}; }},
      {"islands[0]", "outside the map", [](Scenario& s) { s.islands[0].center = {790, 250}; }},
      {"islands[0].solid", "cannot be solid", [](Scenario& s) { s.islands[0].solid = true; }},
      {"islands[0].blocks_sight", "needs \"solid\"", [](Scenario& s) { s.islands[0].blocks_sight = true; }},
      {"islands[0].vertices", "only used when shape is \"polygon\"",
       [](Scenario& s) { s.islands[0].vertices = {{0, 0}, {1, 0}, {0, 1}}; }},
      {"islands[1].objective", "only one objective", [](Scenario& s) { s.islands.push_back(s.islands[0]); }},
  };
  for (const Rule& r : rules) {
    Scenario s = one_island();
    r.break_it(s);
    auto ps = validate_scenario(s);
    EXPECT_TRUE(has_path(ps, r.path, r.needle)) << r.path << " / " << r.needle << "\n got:\n" << dump(ps);
    // One broken field yields exactly one problem: no cascades.
    EXPECT_EQ(ps.size(), 1u) << r.path << "\n" << dump(ps);
  }
}

TEST(Scenario, PolygonIslandProblemsPointAtTheVertex) {
  Scenario s;
  Island is;
  is.shape = IslandShape::Polygon;
  is.vertices = {{300, 200}, {500, 200}, {500, 300}, {450, 300}, {550, 250}, {300, 300}};
  s.islands.push_back(is);
  auto ps = validate_scenario(s);
  ASSERT_EQ(ps.size(), 1u) << dump(ps);
  EXPECT_EQ(ps[0].path, "islands[0].vertices[3]");
  EXPECT_NE(ps[0].message.find("self-intersects at (500, 275)"), std::string::npos) << ps[0].message;

  s.islands[0].vertices = {{300, 200}, {300, 300}, {500, 300}};
  ps = validate_scenario(s);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].path, "islands[0].vertices");
  EXPECT_NE(ps[0].message.find("clockwise"), std::string::npos);

  s.islands[0].vertices = {{300, 200}, {500, 200}, {400, 300}};
  EXPECT_TRUE(validate_scenario(s).empty());
  s.islands[0].vertices[2] = {400, 600};
  ps = validate_scenario(s);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].path, "islands[0]");
  EXPECT_NE(ps[0].message.find("y 200..600"), std::string::npos) << ps[0].message;
}

TEST(Scenario, ProblemsAreAllReportedAtOnce) {
  Scenario s = one_island();
  s.map_size.x = -1;
  s.red.recon = 0;
  s.combat.hit_probability = 2;
  s.islands[0].quasi = 0.5;
  auto ps = validate_scenario(s);
  EXPECT_EQ(ps.size(), 4u) << dump(ps);
  EXPECT_TRUE(has_path(ps, "map.width"));
  EXPECT_TRUE(has_path(ps, "teams.red.recon"));
  EXPECT_TRUE(has_path(ps, "combat.hit_probability"));
  EXPECT_TRUE(has_path(ps, "islands[0].quasi"));
}

TEST(Scenario, FormatProblem) {
  EXPECT_EQ(format_problem("a.json", {"teams.red.recon", "must be >= 1"}), "a.json: teams.red.recon: must be >= 1");
  EXPECT_EQ(format_problem("a.json", {"", "cannot read file"}), "a.json: cannot read file");
}

}  // namespace
}  // namespace skyisle::sim
