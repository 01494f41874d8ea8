// tests/app/test_editor_state.cpp — EditorState: undo/redo snapshots, dirty flag,
// save refusal, polygon placement.
#include <gtest/gtest.h>

#include "app/ui/editor_state.h"
#include "sim/scenario/geometry.h"
#include "ui_test_util.h"

namespace skyisle::app::ui {
namespace {

TEST(EditorState, UndoRedoWalksSnapshotsAndTracksDirty) {
  EditorState ed;
  EXPECT_FALSE(ed.dirty());
  EXPECT_FALSE(ed.can_undo());
  const std::string empty = sim::scenario_to_json(ed.scenario);
  ed.add_island(sim::IslandShape::Ellipse);
  ed.add_island(sim::IslandShape::Rectangle);
  EXPECT_EQ(ed.history_size(), 3u);
  EXPECT_TRUE(ed.dirty());
  EXPECT_TRUE(ed.scenario.islands[0].objective);    // the first island is the capture zone
  EXPECT_FALSE(ed.scenario.islands[1].objective);
  ASSERT_TRUE(ed.undo());
  EXPECT_EQ(ed.scenario.islands.size(), 1u);
  ASSERT_TRUE(ed.undo());
  EXPECT_EQ(sim::scenario_to_json(ed.scenario), empty);
  EXPECT_FALSE(ed.dirty());
  EXPECT_FALSE(ed.undo());
  ASSERT_TRUE(ed.redo());
  ASSERT_TRUE(ed.redo());
  EXPECT_EQ(ed.scenario.islands.size(), 2u);
  EXPECT_FALSE(ed.redo());
  // A new edit after an undo drops the redo branch.
  ed.undo();
  ed.scenario.red.size = 6;
  ed.touch();
  ed.end_frame(false);
  EXPECT_FALSE(ed.can_redo());
  EXPECT_EQ(ed.history_size(), 3u);
}

TEST(EditorState, SaveRefusedWhileInvalidAndFileUntouched) {
  testing::TempCwd tmp("state_save");
  EditorState ed;
  ed.add_island(sim::IslandShape::Triangle);
  ASSERT_TRUE(ed.save("ok.json"));
  const std::string before = testing::read_bytes("ok.json");
  ed.scenario.red.size = 0;
  ed.touch();
  ASSERT_FALSE(ed.problems.empty());
  EXPECT_EQ(ed.problems.front().path, "teams.red.size");
  EXPECT_FALSE(ed.save("ok.json"));
  EXPECT_TRUE(ed.status_is_error);
  EXPECT_NE(ed.status.find("teams.red.size"), std::string::npos);
  EXPECT_EQ(testing::read_bytes("ok.json"), before);
}

TEST(EditorState, PolygonDraftIsOrientedAndChecked) {
  EditorState ed;
  ed.placing_polygon = true;
  // Clockwise clicks are stored CCW (docs/scenario-reference.md, `islands`).
  ed.polygon_draft = {{100, 100}, {100, 200}, {200, 200}, {200, 100}};
  ASSERT_TRUE(ed.finish_polygon());
  ASSERT_EQ(ed.scenario.islands.size(), 1u);
  EXPECT_GT(sim::signed_area(ed.scenario.islands[0].vertices), 0.0);
  EXPECT_EQ(ed.scenario.islands[0].center, (sim::Vec2{150, 150}));
  // A bow-tie is refused and the draft kept for correction.
  ed.placing_polygon = true;
  ed.polygon_draft = {{300, 100}, {400, 200}, {400, 100}, {300, 200}};
  EXPECT_FALSE(ed.finish_polygon());
  EXPECT_TRUE(ed.status_is_error);
  EXPECT_EQ(ed.polygon_draft.size(), 4u);
  EXPECT_EQ(ed.scenario.islands.size(), 1u);
}

TEST(EditorState, OpenFailureKeepsCurrentScenario) {
  // Not JSON: nothing to open; the current scenario stays, the problem is listed.
  EditorState ed;
  ed.add_island(sim::IslandShape::Ellipse);
  EXPECT_FALSE(ed.open(testing::src("tests/data/bad/malformed_json.json")));
  EXPECT_TRUE(ed.status_is_error);
  EXPECT_NE(ed.status.find("malformed_json.json"), std::string::npos);
  EXPECT_EQ(ed.scenario.islands.size(), 1u);
  EXPECT_FALSE(ed.problems.empty());
}

}  // namespace
}  // namespace skyisle::app::ui
