// tests/sim/test_scenario_json.cpp — scenario files: parse errors by path, the
// shipped scenarios, canonical save and round trips (docs/scenario-reference.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sim/scenario/geometry.h"
#include "sim/scenario/scenario.h"

namespace skyisle::sim {
namespace {

namespace fs = std::filesystem;

const std::string kData = SKYISLE_TEST_DATA;
const std::string kScenarios = std::string(SKYISLE_SOURCE_DIR) + "/scenarios";

std::string dump(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps) s += format_problem("f", p) + "\n";
  return s;
}

bool has(const std::vector<Problem>& ps, const std::string& path, const std::string& needle) {
  return std::any_of(ps.begin(), ps.end(), [&](const Problem& p) {
    return p.path == path && p.message.find(needle) != std::string::npos;
  });
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

constexpr const char* kHead = R"("format": "skyisle.scenario", "version": 1)";

ScenarioLoad parse_body(const std::string& body) { return parse_scenario(std::string("{") + kHead + body + "}"); }

TEST(ScenarioJson, MinimalFileGetsEveryStructDefault) {
  ScenarioLoad load = load_scenario_file(kData + "/good/minimal.json");
  ASSERT_TRUE(load.scenario) << dump(load.problems);
  const Scenario& s = *load.scenario;
  Scenario expected;
  Island is;
  is.shape = IslandShape::Rectangle;
  is.objective = true;  // the central island is the objective by default
  expected.islands.push_back(is);
  // The canonical form names every field, so equal text = equal scenarios.
  EXPECT_EQ(scenario_to_json(s), scenario_to_json(expected));
  EXPECT_EQ(s.fighter.max_turn, 0.26);  // exact, not via degrees
  EXPECT_EQ(s.combat.attack_cone, kPi);  // 180 degrees exactly, saved as 180.0
  EXPECT_EQ(s.sensing.fighter_radar_cone, kPi);
  EXPECT_EQ(s.recon.radar_range, 100.0);
  EXPECT_FALSE(s.red.spawn_center.has_value());
  EXPECT_EQ(s.rewards.capture, 14.0);
}

struct BadCase {
  const char* file;
  const char* path;
  const char* needle;
};

const std::vector<BadCase> kBad = {
    {"malformed_json.json", "line 4, column 25", "invalid JSON"},
    {"truncated_json.json", "line 5, column 1", "unexpected end of input"},
    {"empty_file.json", "line 1, column 1", "invalid JSON"},
    {"not_an_object.json", "(document)", "expected an object, got array"},
    {"wrong_type.json", "map.width", "expected a number, got string"},
    {"unknown_field.json", "islands[0].rotaton_deg", "unknown field; did you mean rotation_deg?"},
    {"self_intersecting_polygon.json", "islands[0].vertices[2]", "self-intersects at (400, 250)"},
    {"polygon_two_points.json", "islands[0].vertices", "at least 3 vertices, got 2"},
    {"clockwise_polygon.json", "islands[0].vertices", "clockwise"},
    {"island_outside_map.json", "islands[0]", "outside the map"},
    {"zero_recon.json", "teams.red.recon", "must be in 1..200, got 0"},
    {"recon_more_than_size.json", "teams.blue.recon", "must be <= size (3), got 4"},
    {"negative_radar_range.json", "uav.recon.radar_range", "must be in (0, 30000], got -100"},
    {"zero_size_map.json", "map.width", "must be in [50, 20000], got 0"},
    {"quasi_too_large.json", "islands[0].quasi", "[0, 0.3], got 0.45"},
    {"bad_shape_enum.json", "islands[0].shape", "unknown value \"hexagon\"; expected one of \"ellipse\""},
    {"missing_format_version.json", "format", "missing"},
    {"hit_probability_above_one.json", "combat.hit_probability", "[0, 1], got 1.5"},
    {"vertex_wrong_type.json", "islands[0].vertices[1][1]", "expected a number, got string"},
    {"fractional_team_size.json", "teams.red.size", "expected an integer, got 7.5"},
    {"unsupported_version.json", "version", "unsupported version 2"},
    {"spot_weaker_than_barrage.json", "ew.spot_factor", "<= barrage_factor"},
    {"many_problems.json", "islands[1].objectve", "did you mean objective?"},
    {"duplicate_field.json", "islands[1].quasi", "duplicate field"},
    {"spawn_in_solid_island.json", "teams.red.spawn_center", "touches solid islands[0]"},
    {"polygon_with_center.json", "islands[0].center", "only used when shape is a primitive"},
    {"huge_map.json", "map.width", "must be in [50, 20000], got 1e+39"},
    {"huge_missiles.json", "combat.missiles", "must be in 0..1000, got 65536"},
    {"huge_missile_delay.json", "combat.missile_delay_steps", "must be in 0..10000, got 2147483647"},
    {"misspelt_shape_with_vertices.json", "islands[0].shape", "unknown value \"polygn\""},
    // Files the editor must open and survive (tests/cli/editor_extremes_test.sh).
    {"everything_extreme.json", "map.height", "must be in [50, 20000], got 1e-300"},
    {"island_far_away.json", "islands[0].rotation_deg", "must be in [-360, 360] degrees, got 1e+300"},
    {"map_negative.json", "map.height", "must be in [50, 20000], got -1.7e+308"},
    {"map_width_1e12.json", "map.width", "must be in [50, 20000], got 1e+12"},
    {"map_width_tiny.json", "map.width", "must be in [50, 20000], got 1e-300"},
    {"polygon_huge_vertices.json", "islands[0].vertices[2]", "each coordinate must be in [0, 20000], got [1.7e+308, 1.7e+308]"},
    {"spawn_radius_huge.json", "teams.red.spawn_radius", "must be in [0, 1000], got 1e+30"},
};

TEST(ScenarioJson, EveryBadFileFailsWithItsPath) {
  std::set<std::string> covered;
  for (const BadCase& c : kBad) {
    ScenarioLoad load = load_scenario_file(kData + "/bad/" + c.file);
    EXPECT_FALSE(load.scenario) << c.file;
    EXPECT_TRUE(has(load.problems, c.path, c.needle)) << c.file << " expected " << c.path << ": " << c.needle
                                                      << "\n got:\n" << dump(load.problems);
    covered.insert(c.file);
  }
  // A bad file added without an expectation here is a test gap: fail.
  for (const auto& e : fs::directory_iterator(kData + "/bad"))
    EXPECT_TRUE(covered.count(e.path().filename().string())) << "no expectation for " << e.path();
  EXPECT_GE(covered.size(), 12u);
}

TEST(ScenarioJson, CascadesAreSuppressedAndAllProblemsReported) {
  ScenarioLoad v = load_scenario_file(kData + "/bad/vertex_wrong_type.json");
  EXPECT_EQ(v.problems.size(), 1u) << dump(v.problems);  // not also "needs 3 vertices"
  // An unknown shape is the only problem: not also "vertices: only used when
  // shape is polygon" from checking the island as the default ellipse.
  ScenarioLoad shape = load_scenario_file(kData + "/bad/misspelt_shape_with_vertices.json");
  EXPECT_EQ(shape.problems.size(), 1u) << dump(shape.problems);
  ScenarioLoad m = load_scenario_file(kData + "/bad/many_problems.json");
  EXPECT_EQ(m.problems.size(), 9u) << dump(m.problems);
  for (const char* path : {"islands[1].objectve", "teams.red.formation", "max_steps", "islands[0].quasi",
                           "islands[1].size", "teams.red.size", "combat.missiles", "ew.frequencies",
                           "capture.capture_steps"})
    EXPECT_TRUE(has(m.problems, path, "")) << path;
  ScenarioLoad f = load_scenario_file(kData + "/bad/missing_format_version.json");
  EXPECT_TRUE(has(f.problems, "version", "missing"));
}

TEST(ScenarioJson, MissingAndUnreadableFilesAreProblemsNotCrashes) {
  ScenarioLoad a = load_scenario_file(kData + "/does_not_exist.json");
  ASSERT_EQ(a.problems.size(), 1u);
  EXPECT_NE(a.problems[0].message.find("cannot read file"), std::string::npos);
  ScenarioLoad d = load_scenario_file(kData);  // a directory
  ASSERT_EQ(d.problems.size(), 1u);
  EXPECT_NE(d.problems[0].message.find("not a regular file"), std::string::npos);
}

TEST(ScenarioJson, UnknownFieldWithoutCloseMatchListsKnownFields) {
  ScenarioLoad l = parse_body(R"(, "map": {"width": 800, "zzzzzzzz": 1})");
  ASSERT_EQ(l.problems.size(), 1u) << dump(l.problems);
  EXPECT_EQ(l.problems[0].path, "map.zzzzzzzz");
  EXPECT_NE(l.problems[0].message.find("known fields: width height"), std::string::npos) << l.problems[0].message;
  ScenarioLoad t = parse_body(R"(, "teams": {"red": {"recn": 2}}, "combat": {"hit_probabilty": 0.5})");
  EXPECT_TRUE(has(t.problems, "teams.red.recn", "did you mean recon?")) << dump(t.problems);
  EXPECT_TRUE(has(t.problems, "combat.hit_probabilty", "did you mean hit_probability?")) << dump(t.problems);
}

TEST(ScenarioJson, DuplicateKeysAreReportedWithTheirPath) {
  ScenarioLoad l = parse_body(R"(, "islands": [{"shape": "polygon", "vertices": [[1, 2], [3, 4], [5, {"x": 1}]]},
      {"shape": "ellipse", "shape": "ellipse"}], "map": {"width": 800, "width": 800}, "name": "a", "name": "b")");
  EXPECT_TRUE(has(l.problems, "islands[1].shape", "duplicate field")) << dump(l.problems);
  EXPECT_TRUE(has(l.problems, "map.width", "duplicate field"));
  EXPECT_TRUE(has(l.problems, "name", "duplicate field"));
  EXPECT_TRUE(has(l.problems, "islands[0].vertices[2][1]", "expected a number, got object"));
  EXPECT_FALSE(l.scenario);
}

TEST(ScenarioJson, HostileSizesAreRefusedQuickly) {
  ScenarioLoad deep = parse_scenario(std::string(100000, '[') + std::string(100000, ']'));
  ASSERT_EQ(deep.problems.size(), 1u);
  EXPECT_NE(deep.problems[0].message.find("nested deeper than 32"), std::string::npos) << deep.problems[0].message;
  std::string verts;
  for (int i = 0; i < 5000; ++i) {
    if (i) verts += ',';
    verts += '[';
    verts += std::to_string(i % 700);
    verts += ",1]";
  }
  ScenarioLoad big = parse_body(R"(, "islands": [{"shape": "polygon", "vertices": [)" + verts + "]}]");
  ASSERT_EQ(big.problems.size(), 1u) << dump(big.problems);
  EXPECT_EQ(big.problems[0].path, "islands[0].vertices");
  EXPECT_NE(big.problems[0].message.find("at most 256 vertices, got 5000"), std::string::npos);
}

TEST(ScenarioJson, TypeErrorsNameTheJsonType) {
  ScenarioLoad l = parse_body(
      R"(, "max_steps": "long", "islands": {"a": 1}, "ew": {"enabled": 1}, "teams": {"red": {"spawn_center": [1]}},
          "islands_x": 0, "sensing": [], "rewards": {"profile": 3})");
  EXPECT_TRUE(has(l.problems, "max_steps", "expected an integer, got string")) << dump(l.problems);
  EXPECT_TRUE(has(l.problems, "islands", "expected an array, got object"));
  EXPECT_TRUE(has(l.problems, "ew.enabled", "expected true or false, got number"));
  EXPECT_TRUE(has(l.problems, "teams.red.spawn_center", "expected [x, y], got an array of 1"));
  EXPECT_TRUE(has(l.problems, "islands_x", "did you mean islands?"));
  EXPECT_TRUE(has(l.problems, "sensing", "expected an object, got array"));
  EXPECT_TRUE(has(l.problems, "rewards.profile", "expected a string, got number"));
  EXPECT_EQ(l.problems.size(), 7u) << dump(l.problems);
}

TEST(ScenarioJson, IntegerRangeAndSeedSign) {
  ScenarioLoad l = parse_body(R"(, "max_steps": 99999999999, "islands": [{"quasi_seed": -3}])");
  EXPECT_TRUE(has(l.problems, "max_steps", "integer out of range")) << dump(l.problems);
  EXPECT_TRUE(has(l.problems, "islands[0].quasi_seed", "non-negative integer, got -3"));
  ScenarioLoad big = parse_body(R"(, "islands": [{"quasi_seed": 18446744073709551615}])");
  ASSERT_TRUE(big.scenario) << dump(big.problems);
  EXPECT_EQ(big.scenario->islands[0].quasi_seed, 18446744073709551615ULL);
}

TEST(ScenarioJson, AnglesAreDegreesInJsonAndRadiansInside) {
  ScenarioLoad l = parse_body(R"(, "islands": [{"rotation_deg": 30}], "flight": {"max_roll_deg": 45},
      "uav": {"fighter": {"max_turn_deg": 10}}, "combat": {"attack_cone_deg": 90},
      "ew": {"jam_sector_deg": 20}, "sensing": {"fighter_radar_cone_deg": 60, "bearing_noise_deg": 2})");
  ASSERT_TRUE(l.scenario) << dump(l.problems);
  const Scenario& s = *l.scenario;
  EXPECT_DOUBLE_EQ(s.islands[0].rotation, kPi / 6);
  EXPECT_DOUBLE_EQ(s.flight.max_roll, kPi / 4);
  EXPECT_DOUBLE_EQ(s.fighter.max_turn, deg_to_rad(10.0));
  EXPECT_DOUBLE_EQ(s.combat.attack_cone, kPi / 2);
  EXPECT_DOUBLE_EQ(s.ew.jam_sector, deg_to_rad(20.0));
  EXPECT_DOUBLE_EQ(s.sensing.fighter_radar_cone, kPi / 3);
  EXPECT_DOUBLE_EQ(s.sensing.bearing_noise, deg_to_rad(2.0));
  const std::string out = scenario_to_json(s);
  EXPECT_NE(out.find("\"rotation_deg\": 30.0"), std::string::npos) << out;
  EXPECT_NE(out.find("\"max_roll_deg\": 45.0"), std::string::npos);
  EXPECT_NE(out.find("\"fighter_radar_cone_deg\": 60.0"), std::string::npos);
  EXPECT_NE(out.find("\"max_roll_rate_deg\": 15.0"), std::string::npos);
}

TEST(ScenarioJson, Table1ProfileZeroesCaptureUnlessGiven) {
  ScenarioLoad a = parse_body(R"(, "rewards": {"profile": "table1"})");
  ASSERT_TRUE(a.scenario);
  EXPECT_EQ(a.scenario->rewards.profile, RewardProfile::Table1);
  EXPECT_EQ(a.scenario->rewards.capture, 0.0);
  EXPECT_EQ(a.scenario->rewards.kill, 1.0);
  ScenarioLoad b = parse_body(R"(, "rewards": {"capture": 5, "profile": "table1", "allocation": "dynamic"})");
  ASSERT_TRUE(b.scenario);
  EXPECT_EQ(b.scenario->rewards.capture, 5.0);
  EXPECT_EQ(b.scenario->rewards.allocation, RewardAllocation::Dynamic);
  ScenarioLoad c = parse_body(R"(, "rewards": {"profile": "default"})");
  ASSERT_TRUE(c.scenario);
  EXPECT_EQ(c.scenario->rewards.capture, 14.0);
}

TEST(ScenarioJson, ObjectiveDefaultsToTheCentralIslandOnlyWhenUnsaid) {
  ScenarioLoad a = parse_body(R"(, "islands": [{"center": [100, 100], "size": [40, 40]}, {"size": [50, 50]},
      {"center": [700, 400], "size": [40, 40]}])");
  ASSERT_TRUE(a.scenario) << dump(a.problems);
  EXPECT_EQ(a.scenario->objective_index(), 1);
  EXPECT_FALSE(a.scenario->islands[0].objective);
  EXPECT_FALSE(a.scenario->islands[2].objective);
  ScenarioLoad b = parse_body(R"(, "islands": [{"size": [50, 50], "objective": false}])");
  ASSERT_TRUE(b.scenario);
  EXPECT_EQ(b.scenario->objective_index(), -1);
  ScenarioLoad c = parse_body(R"(, "islands": [])");
  ASSERT_TRUE(c.scenario);
  EXPECT_EQ(c.scenario->objective_index(), -1);
}

std::vector<fs::path> shipped() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kScenarios))
    if (e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ScenarioJson, ShippedScenariosAreTheSixScalesTimesThreeShapesPlusDefault) {
  std::set<std::string> names;
  for (const auto& p : shipped()) names.insert(p.filename().string());
  // 18 paper scales x shapes, default.json, and two beyond the paper (20 v 20, 50 v 50).
  EXPECT_EQ(names.size(), 21u);
  for (int n : {20, 50}) {
    ScenarioLoad big = load_scenario_file(kScenarios + "/" + std::to_string(n) + "v" + std::to_string(n) + "_rectangle.json");
    ASSERT_TRUE(big.scenario) << dump(big.problems);
    EXPECT_EQ(big.scenario->red.size, n);
    EXPECT_EQ(big.scenario->blue.size, n);
  }
  for (int n = 5; n <= 10; ++n) {
    for (const char* shape : {"ellipse", "rectangle", "triangle"}) {
      const std::string f = std::to_string(n) + "v" + std::to_string(n) + "_" + shape + ".json";
      ASSERT_TRUE(names.count(f)) << f;
      ScenarioLoad l = load_scenario_file(kScenarios + "/" + f);
      ASSERT_TRUE(l.scenario) << f << "\n" << dump(l.problems);
      const Scenario& s = *l.scenario;
      EXPECT_EQ(s.red.size, n);
      EXPECT_EQ(s.blue.size, n);
      EXPECT_EQ(s.red.recon, 2);  // paper 4.3: two reconnaissance aircraft per side
      EXPECT_EQ(s.blue.recon, 2);
      ASSERT_EQ(s.objective_index(), 0);
      const Island& is = s.islands[0];
      EXPECT_EQ(is.center, (Vec2{400.0, 250.0}));  // centre of the 800 x 500 map
      EXPECT_GE(is.quasi, 0.15);
      EXPECT_LE(is.quasi, 0.2);
      const std::string sh = shape;
      EXPECT_EQ(is.shape, sh == "ellipse" ? IslandShape::Ellipse
                          : sh == "rectangle" ? IslandShape::Rectangle
                                              : IslandShape::Triangle);
      // Sizeable island: at least 8000 u^2 (2 % of the map).
      EXPECT_GT(signed_area(island_outline(is)), 8000.0) << f;
    }
  }
  ScenarioLoad d = load_scenario_file(kScenarios + "/default.json");
  ASSERT_TRUE(d.scenario) << dump(d.problems);
  EXPECT_EQ(d.scenario->red.size, 7);
  EXPECT_EQ(d.scenario->islands.at(0).shape, IslandShape::Rectangle);
  EXPECT_GT(d.scenario->islands.at(0).quasi, 0.0);
}

TEST(ScenarioJson, RoundTripIsIdentityAndResaveIsByteIdentical) {
  for (const auto& p : shipped()) {
    ScenarioLoad a = load_scenario_file(p.string());
    ASSERT_TRUE(a.scenario) << p;
    const std::string t1 = scenario_to_json(*a.scenario);
    ScenarioLoad b = parse_scenario(t1);
    ASSERT_TRUE(b.scenario) << p << "\n" << dump(b.problems);
    const std::string t2 = scenario_to_json(*b.scenario);
    EXPECT_EQ(t1, t2) << p;
    // Identity on the fields the arena uses, bit for bit.
    const Scenario &x = *a.scenario, &y = *b.scenario;
    EXPECT_EQ(island_outline(x.islands[0]), island_outline(y.islands[0])) << p;
    EXPECT_EQ(x.fighter.max_turn, y.fighter.max_turn);
    EXPECT_EQ(x.flight.max_roll, y.flight.max_roll);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.description, y.description);
    EXPECT_EQ(scenario_to_json(*parse_scenario(t2).scenario), t2);
  }
}

TEST(ScenarioJson, UnusualValuesRoundTripExactly) {
  Scenario s;
  Island poly;
  poly.shape = IslandShape::Polygon;
  poly.name = "L \"quoted\" \xc3\xa9le";
  poly.vertices = {{100.1, 100.2}, {200.3, 100.0}, {200.0, 140.0}, {140.0, 140.0}, {140.0, 200.0}, {0.1 + 0.2, 200}};
  poly.quasi = 0.1 + 0.1 + 0.1 - 0.0000001;
  poly.quasi_seed = 0xdeadbeefcafef00dULL;
  poly.objective = true;
  s.islands.push_back(poly);
  Island rock;
  rock.shape = IslandShape::Triangle;
  rock.center = {650.5, 120.25};
  rock.size = {33.333333333333336, 41.0};
  rock.rotation = deg_to_rad(123.456789);
  rock.solid = true;
  rock.blocks_sight = true;
  s.islands.push_back(rock);
  s.name = "odd";
  s.description = "line1\nline2";
  s.map_size = {1234.5, 678.9};
  s.max_steps = 777;
  s.red.spawn_center = Vec2{10.5, 20.25};
  s.red.formation = Formation::Circle;
  s.blue.formation = Formation::Line;
  s.blue.policy = "checkpoint:runs/a.safetensors";
  s.recon.max_turn = deg_to_rad(7.77);
  s.combat.hit_probability = 1.0 / 3.0;
  s.combat.uav_collisions = true;
  s.ew.enabled = false;
  s.sensing.line_of_sight = true;
  s.sensing.bearing_noise = deg_to_rad(1.5);
  s.rewards.profile = RewardProfile::Table1;
  s.rewards.capture = 0.7;
  s.rewards.allocation = RewardAllocation::Team;
  ASSERT_TRUE(validate_scenario(s).empty()) << dump(validate_scenario(s));
  const std::string t1 = scenario_to_json(s);
  ScenarioLoad l = parse_scenario(t1);
  ASSERT_TRUE(l.scenario) << dump(l.problems);
  const Scenario& r = *l.scenario;
  EXPECT_EQ(r.islands[0].vertices, poly.vertices);
  EXPECT_EQ(r.islands[0].quasi, poly.quasi);
  EXPECT_EQ(r.islands[0].quasi_seed, poly.quasi_seed);
  EXPECT_EQ(r.islands[0].name, poly.name);
  EXPECT_EQ(r.islands[1].rotation, rock.rotation);
  EXPECT_EQ(r.islands[1].size, rock.size);
  EXPECT_TRUE(r.islands[1].blocks_sight);
  EXPECT_EQ(r.recon.max_turn, s.recon.max_turn);
  EXPECT_EQ(r.sensing.bearing_noise, s.sensing.bearing_noise);
  EXPECT_EQ(r.combat.hit_probability, 1.0 / 3.0);
  EXPECT_EQ(r.red.spawn_center, s.red.spawn_center);
  EXPECT_FALSE(r.blue.spawn_center.has_value());
  EXPECT_EQ(r.blue.policy, s.blue.policy);
  EXPECT_EQ(r.description, s.description);
  EXPECT_EQ(r.rewards.capture, 0.7);  // explicit capture survives the table1 profile
  EXPECT_EQ(r.max_steps, 777);
  EXPECT_EQ(scenario_to_json(r), t1);
}

TEST(ScenarioJson, CanonicalKeyOrderIsFixed) {
  const std::string t = scenario_to_json(Scenario{});
  const std::vector<std::string> keys = {"\"format\"", "\"version\"", "\"name\"", "\"description\"", "\"map\"",
                                         "\"max_steps\"", "\"islands\"", "\"teams\"", "\"uav\"", "\"flight\"",
                                         "\"combat\"", "\"ew\"", "\"sensing\"", "\"capture\"", "\"rewards\""};
  size_t pos = 0;
  for (const auto& k : keys) {
    size_t at = t.find(k, pos);
    ASSERT_NE(at, std::string::npos) << k;
    pos = at;
  }
  EXPECT_EQ(t.rfind("{\n  \"format\": \"skyisle.scenario\",\n  \"version\": 1,", 0), 0u) << t.substr(0, 80);
}

TEST(ScenarioJson, SaveIsAtomicAndReportsFailures) {
  const fs::path dir = fs::temp_directory_path() / ("skyisle_scen_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(dir);
  const std::string path = (dir / "out.json").string();
  Scenario s;
  s.name = "saved";
  std::string err;
  ASSERT_TRUE(save_scenario_file(s, path, &err)) << err;
  EXPECT_EQ(read_all(path), scenario_to_json(s));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  ScenarioLoad l = load_scenario_file(path);
  ASSERT_TRUE(l.scenario) << dump(l.problems);
  EXPECT_EQ(l.scenario->name, "saved");
  // Overwrite keeps a complete file.
  s.name = "again";
  ASSERT_TRUE(save_scenario_file(s, path, &err)) << err;
  EXPECT_EQ(load_scenario_file(path).scenario->name, "again");
  // Unwritable target: false, a message naming the file, nothing left behind.
  const std::string bad = (dir / "no_such_dir" / "x.json").string();
  err.clear();
  EXPECT_FALSE(save_scenario_file(s, bad, &err));
  EXPECT_NE(err.find(bad), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace skyisle::sim
