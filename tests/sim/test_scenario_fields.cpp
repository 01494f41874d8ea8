// tests/sim/test_scenario_fields.cpp — walks the scenario field table
// (sim/scenario/scenario_fields.h): every row is read, written and range-checked, and
// docs/scenario-reference.md is the text generated from it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_fields.h"

using namespace skyisle::sim;

namespace {

using Json = nlohmann::ordered_json;

// A value different from the default and inside the documented range, so a
// row that is not read or not written shows up as a difference.
template <class S>
void perturb(const Field<S>& f, S& s) {
  std::visit(
      [&](auto m) {
        using M = decltype(m);
        const FieldRange& r = f.range;
        auto inside = [&](double v) {
          // Move towards the middle of the range by a step that survives a
          // degrees round trip.
          double t = r.none ? v + 1.0 : v + (r.hi - r.lo) * 0.01 + 0.25;
          if (!r.none && t > r.hi) t = (r.lo + r.hi) * 0.5;
          return t;
        };
        if constexpr (std::is_same_v<M, double S::*>) {
          if (f.degrees) {
            double t = std::floor(rad_to_deg(s.*m)) - 1.0;
            if (!(r.lo_open ? t > r.lo : t >= r.lo)) t = std::round((r.lo + r.hi) * 0.5);
            s.*m = deg_to_rad(t);
          } else {
            s.*m = inside(s.*m);
          }
        } else if constexpr (std::is_same_v<M, int S::*>) {
          s.*m = s.*m + 1 <= int(r.hi) ? s.*m + 1 : s.*m - 1;
        } else if constexpr (std::is_same_v<M, uint64_t S::*>) {
          s.*m += 12345;
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          s.*m = !(s.*m);
        } else if constexpr (std::is_same_v<M, std::string S::*>) {
          s.*m += "x";
        } else if constexpr (std::is_same_v<M, Vec2 S::*>) {
          s.*m = s.*m + Vec2{1.5, 2.5};
        } else if constexpr (std::is_same_v<M, Vec2Component<S>>) {
          (m.axis == 0 ? (s.*m.vec).x : (s.*m.vec).y) += 10.0;
        } else if constexpr (std::is_same_v<M, std::optional<Vec2> S::*>) {
          s.*m = Vec2{123.0, 234.0};
        } else if constexpr (std::is_same_v<M, std::vector<Vec2> S::*>) {
          s.*m = {{300, 200}, {500, 200}, {500, 300}, {300, 300}};
        } else {
          m.set(s, (m.get(s) + 1) % int(m.names.size()));
        }
      },
      f.member);
}

}  // namespace

// Every row of every section: a changed value survives save -> load, and the
// canonical output changes (so the writer writes it and the reader reads it).
TEST(ScenarioFields, EveryFieldRoundTripsThroughJson) {
  const Scenario base;
  const std::string base_json = scenario_to_json(base);
  size_t rows = 0;
  for_each_section([&](const auto& sec) {
    for (const auto& f : *sec.fields) {
      Scenario s;
      perturb(f, sec.get(s));
      const std::string json = scenario_to_json(s);
      const std::string where = std::string(sec.path) + "." + f.key;
      EXPECT_NE(json, base_json) << where << " is not written";
      const ScenarioLoad back = parse_scenario(json);
      if (!back.scenario) {
        ADD_FAILURE() << where << ": perturbed value does not validate: " << back.problems.at(0).path << ": "
                      << back.problems.at(0).message;
        continue;
      }
      EXPECT_EQ(scenario_to_json(*back.scenario), json) << where << " does not round-trip";
      ++rows;
    }
  });
  // Island rows, on one island of each kind.
  for (const auto& f : island_fields()) {
    for (IslandShape shape : {IslandShape::Rectangle, IslandShape::Polygon}) {
      const bool polygon = shape == IslandShape::Polygon;
      if ((f.applies == Applies::Primitive && polygon) || (f.applies == Applies::Polygon && !polygon)) continue;
      Scenario s;
      Island is;
      is.shape = shape;
      if (polygon) is.vertices = {{300, 200}, {500, 200}, {500, 300}, {300, 300}};
      s.islands = {is};
      const std::string before = scenario_to_json(s);
      if (std::string_view(f.key) == "shape") continue;  // changing it changes which rows apply
      perturb(f, s.islands[0]);
      if (std::string_view(f.key) == "blocks_sight") s.islands[0].solid = true;  // needs solid
      if (polygon && std::string_view(f.key) == "vertices") s.islands[0].vertices = {{310, 200}, {500, 210}, {480, 300}, {300, 300}};
      const std::string json = scenario_to_json(s);
      EXPECT_NE(json, before) << "islands[0]." << f.key << " is not written";
      const ScenarioLoad back = parse_scenario(json);
      ASSERT_TRUE(back.scenario) << "islands[0]." << f.key << ": " << back.problems.at(0).message;
      EXPECT_EQ(scenario_to_json(*back.scenario), json) << "islands[0]." << f.key;
      ++rows;
    }
  }
  EXPECT_GE(rows, 70u);
}

// Known keys come from the table: every key of the canonical output is a row
// (or a section), and a misspelt key of any section gets a suggestion.
TEST(ScenarioFields, UnknownKeysAreSuggestedFromTheTable) {
  for_each_section([&](const auto& sec) {
    if (std::string_view(sec.path).empty()) return;
    for (const auto& f : *sec.fields) {
      Json doc = Json::parse(scenario_to_json(Scenario{}));
      Json* at = &doc;
      std::string p = sec.path;
      size_t pos = 0;
      while (true) {
        const size_t dot = p.find('.', pos);
        at = &(*at)[p.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos)];
        if (dot == std::string::npos) break;
        pos = dot + 1;
      }
      const std::string key = f.key;
      const std::string typo = key.substr(0, key.size() - 1) + "q";  // last letter wrong
      (*at)[typo] = (*at)[key];
      at->erase(key);
      const ScenarioLoad l = parse_scenario(doc.dump());
      ASSERT_FALSE(l.problems.empty()) << typo;
      EXPECT_EQ(l.problems[0].path, p + "." + typo);
      EXPECT_NE(l.problems[0].message.find("did you mean " + key + "?"), std::string::npos)
          << p << "." << typo << ": " << l.problems[0].message;
    }
  });
}

// Every numeric row has a range, and a value just outside it is refused by
// validate_scenario with the field's JSON path.
TEST(ScenarioFields, EveryNumericFieldHasARangeThatValidateEnforces) {
  for_each_section([&](const auto& sec) {
    for (const auto& f : *sec.fields) {
      const std::string where = std::string(sec.path).empty() ? f.key : std::string(sec.path) + "." + f.key;
      std::visit(
          [&](auto m) {
            using M = decltype(m);
            using S = std::remove_reference_t<decltype(sec.get(std::declval<Scenario&>()))>;
            if constexpr (std::is_same_v<M, double S::*> || std::is_same_v<M, int S::*>) {
              ASSERT_FALSE(f.range.none) << where << " has no range";
              Scenario s;
              const double over = f.range.hi + std::max(1.0, std::abs(f.range.hi));
              if constexpr (std::is_same_v<M, int S::*>)
                sec.get(s).*m = int(std::min(over, 2e9));
              else
                sec.get(s).*m = f.degrees ? deg_to_rad(over) : over;
              bool found = false;
              for (const Problem& p : validate_scenario(s)) found |= p.path == where;
              EXPECT_TRUE(found) << where << " = " << over << " passes validation";
            }
          },
          f.member);
    }
  });
}

TEST(ScenarioFields, EnumNamesLiveBesideTheEnums) {
  EXPECT_STREQ(kIslandShapeNames[int(IslandShape::Polygon)], "polygon");
  EXPECT_STREQ(kFormationNames[int(Formation::Circle)], "circle");
  EXPECT_STREQ(kRewardAllocationNames[int(RewardAllocation::Dynamic)], "dynamic");
  EXPECT_STREQ(kRewardProfileNames[int(RewardProfile::Table1)], "table1");
}

// docs/scenario-reference.md is generated from the table; regenerate it with
// `skyisle validate --reference > docs/scenario-reference.md`.
TEST(ScenarioFields, ReferencePageIsInSyncWithTheTable) {
  std::ifstream in(std::string(SKYISLE_TEST_DATA) + "/../../docs/scenario-reference.md");
  ASSERT_TRUE(in) << "docs/scenario-reference.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), scenario_reference_markdown())
      << "docs/scenario-reference.md is stale: run `skyisle validate --reference > docs/scenario-reference.md`";
  // Every field is documented.
  const std::string doc = scenario_reference_markdown();
  // The quoted key is built with append, not `"`" + std::string(...)`: GCC 12 at -O3
  // reports a false -Wrestrict on that operator+ chain.
  auto quoted = [](const char* key) { return std::string("`").append(key).append("`"); };
  for_each_section([&](const auto& sec) {
    for (const auto& f : *sec.fields)
      EXPECT_NE(doc.find(quoted(f.key)), std::string::npos) << sec.path << "." << f.key;
  });
  for (const auto& f : island_fields()) EXPECT_NE(doc.find(quoted(f.key)), std::string::npos);
}

// A team's spawn area must keep spawn_clearance from solid islands (the field
// added to show that a parameter is one struct member plus one table row).
TEST(ScenarioFields, SpawnClearanceWidensTheSpawnCheck) {
  Scenario s;
  Island reef;
  reef.shape = IslandShape::Rectangle;
  reef.center = {100, 450};  // 190 u above red's default spawn centre (100, 250)
  reef.size = {100, 20};
  reef.solid = true;
  s.islands = {reef};
  auto spawn_problem = [](const Scenario& sc) {
    for (const Problem& p : validate_scenario(sc))
      if (p.path == "teams.red.spawn_center") return true;
    return false;
  };
  EXPECT_FALSE(spawn_problem(s));
  s.red.spawn_clearance = 150.0;
  EXPECT_TRUE(spawn_problem(s));
  const ScenarioLoad back = parse_scenario(scenario_to_json(s));
  ASSERT_FALSE(back.scenario);
  EXPECT_EQ(back.problems.at(0).path, "teams.red.spawn_center");
}
