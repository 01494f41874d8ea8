// tests/app/test_ui_script.cpp — scripted sessions through the real interface
// (tests/ui/: building a scenario from nothing, undo/redo, bad input) and script
// step errors.
#include <gtest/gtest.h>

#include "sim/scenario/scenario.h"
#include "ui_test_util.h"

namespace skyisle::app::ui {
namespace {
namespace fs = std::filesystem;
using testing::read_bytes;
using testing::src;

// Writes the canonical form of a shipped scenario, so byte comparisons mean
// "the editor wrote exactly what it read".
void write_canonical(const std::string& from, const std::string& to) {
  const sim::ScenarioLoad l = sim::load_scenario_file(from);
  ASSERT_TRUE(l.scenario.has_value()) << from;
  std::ofstream(to, std::ios::binary) << sim::scenario_to_json(*l.scenario);
}

TEST(UiScript, CreatesScenarioFromNothingThroughTheUi) {
  testing::TempCwd tmp("create");
  HeadlessUi ui(1600, 900);
  ScriptRunner r(ui, {"frames", false, {}});
  r.run(load_script(src("tests/ui/create_scenario.json")), "create_scenario.json");
  ASSERT_TRUE(fs::exists("created_scenario.json"));
  const sim::ScenarioLoad l = sim::load_scenario_file("created_scenario.json");
  ASSERT_TRUE(l.scenario.has_value()) << (l.problems.empty() ? "" : l.problems[0].message);
  const sim::Scenario& s = *l.scenario;
  ASSERT_EQ(s.islands.size(), 2u);
  EXPECT_EQ(s.islands[0].shape, sim::IslandShape::Triangle);
  EXPECT_EQ(s.islands[0].center, (sim::Vec2{400, 330}));   // dragged 80 u up at 1 px/u
  EXPECT_TRUE(s.islands[0].objective);
  EXPECT_EQ(s.islands[1].shape, sim::IslandShape::Polygon);
  ASSERT_EQ(s.islands[1].vertices.size(), 4u);
  EXPECT_EQ(s.islands[1].vertices[2], (sim::Vec2{440, 160}));  // the dragged vertex
  EXPECT_EQ(s.red.size, 6);
  EXPECT_EQ(s.blue.size, 6);
  EXPECT_EQ(read_bytes("created_scenario.json"), read_bytes(src("tests/ui/create_scenario.expected.json")));
  for (const char* f : {"01_new", "02_triangle", "03_placing_polygon", "04_polygon", "05_saved"}) {
    const fs::path p = fs::path("frames") / (std::string(f) + ".png");
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 10000u) << p;
  }
}

TEST(UiScript, UndoRedoRoundTripRestoresTheOriginalBytes) {
  testing::TempCwd tmp("undo");
  write_canonical(src("scenarios/7v7_triangle.json"), "orig.json");
  HeadlessUi ui(1600, 900);
  ASSERT_TRUE(ui.app().editor.open("orig.json"));
  ScriptRunner r(ui, {"frames", false, {}});
  r.run(load_script(src("tests/ui/undo_redo.json")), "undo_redo.json");
  EXPECT_EQ(read_bytes("undone.json"), read_bytes("orig.json"));
  const sim::ScenarioLoad redone = sim::load_scenario_file("redone.json");
  ASSERT_TRUE(redone.scenario.has_value());
  EXPECT_EQ(redone.scenario->red.size, 9);
  EXPECT_EQ(redone.scenario->combat.damage, 50.0);
  ASSERT_EQ(redone.scenario->islands.size(), 2u);
  EXPECT_EQ(redone.scenario->islands[1].center, (sim::Vec2{600, 120}));
  EXPECT_NE(read_bytes("redone.json"), read_bytes("orig.json"));
}

TEST(UiScript, BadInputsShowErrorsAndChangeNothingOnDisk) {
  testing::TempCwd tmp("bad");
  write_canonical(src("tests/ui/polygon_island.json"), "orig.json");
  // A corrupted replay: one payload byte flipped (the trailing CRC notices).
  std::string rep = read_bytes(src("tests/data/replays/render_battle_7v7.skyrep"));
  ASSERT_GT(rep.size(), 1000u);
  rep[rep.size() / 2] = char(rep[rep.size() / 2] ^ 0x5a);
  std::ofstream("corrupt.skyrep", std::ios::binary) << rep;
  const std::string orig = read_bytes("orig.json");
  HeadlessUi ui(1600, 900);
  ASSERT_TRUE(ui.app().editor.open("orig.json"));
  const std::vector<sim::Vec2> vertices = ui.app().editor.scenario.islands[0].vertices;
  ScriptRunner r(ui, {"frames", false, {}});
  r.run(load_script(src("tests/ui/bad_inputs.json")), "bad_inputs.json");
  EXPECT_EQ(read_bytes("orig.json"), orig);
  EXPECT_EQ(ui.app().editor.scenario.islands[0].vertices, vertices);   // drag was undone
  EXPECT_FALSE(ui.app().replay.loaded());
  EXPECT_TRUE(ui.app().replay.status_is_error());
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(".")) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);   // orig.json and corrupt.skyrep: nothing was written
}

std::string script_error(const nlohmann::json& steps) {
  HeadlessUi ui(800, 600);
  try {
    testing::run_steps(ui, steps);
  } catch (const ScriptError& e) {
    return e.what();
  }
  return "";
}

TEST(UiScript, StepsThatCannotBeCarriedOutNameTheStep) {
  std::string e = script_error(nlohmann::json::parse(R"([{"wait": 1}, {"click_widget": "Launch missiles"}])"));
  EXPECT_NE(e.find("step 1 (click_widget)"), std::string::npos) << e;
  EXPECT_NE(e.find("no widget labelled \"Launch missiles\""), std::string::npos) << e;
  e = script_error(nlohmann::json::parse(R"([{"click": [5000, 10]}])"));
  EXPECT_NE(e.find("step 0 (click)"), std::string::npos) << e;
  EXPECT_NE(e.find("off-screen"), std::string::npos) << e;
  e = script_error(nlohmann::json::parse(R"([{"teleport": 1}])"));
  EXPECT_NE(e.find("unknown step \"teleport\""), std::string::npos) << e;
  e = script_error(nlohmann::json::parse(R"([{"expect_problem": "islands[0]"}])"));
  EXPECT_NE(e.find("expected a validation problem at \"islands[0]\""), std::string::npos) << e;
  e = script_error(nlohmann::json::parse(R"([{"key": "Hyper+Q"}])"));
  EXPECT_NE(e.find("unknown modifier"), std::string::npos) << e;
}

TEST(UiScript, SameScriptGivesIdenticalFrames) {
  const nlohmann::json steps = nlohmann::json::parse(
      R"([{"click_widget": "Add rectangle"}, {"drag": {"from": {"map": [400, 250]}, "to": {"map": [300, 200]}}}])");
  render::Image a, b;
  {
    HeadlessUi ui(1600, 900);
    testing::run_steps(ui, steps);
    ui.capture(a);
  }
  {
    HeadlessUi ui(1600, 900);
    testing::run_steps(ui, steps);
    ui.capture(b);
  }
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_TRUE(a.rgba == b.rgba);
}

}  // namespace
}  // namespace skyisle::app::ui
