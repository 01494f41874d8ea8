// tests/app/test_ui_snapshots.cpp — UI snapshot tests against the PNG goldens in
// tests/golden/ui/: the editor with each shipped shape, the inspector of a
// polygon island, the replay viewer mid-battle, the dashboard with two runs
// overlaid. A mismatch writes ACTUAL and DIFF PNGs beside the temp dir and fails.
// SKYISLE_UPDATE_GOLDENS=1 rewrites the goldens (then look at them).
#include <gtest/gtest.h>

#include <cstdlib>

#include "render/image_compare.h"
#include "render/png_writer.h"
#include "ui_test_util.h"

namespace skyisle::app::ui {
namespace {
namespace fs = std::filesystem;
using testing::src;

constexpr int kW = 1600, kH = 900;

render::Image settle(HeadlessUi& ui, int frames = 3) {
  for (int i = 0; i < frames; ++i) ui.frame();
  render::Image img;
  ui.capture(img);
  return img;
}

// Compares with the golden; returns the comparison for tests that expect a miss.
render::CompareResult against_golden(const render::Image& img, const std::string& name, bool update_allowed = true) {
  const std::string golden = src("tests/golden/ui/" + name + ".png");
  if (update_allowed && std::getenv("SKYISLE_UPDATE_GOLDENS")) {
    fs::create_directories(fs::path(golden).parent_path());
    render::write_png(golden, img);
  }
  const render::Image expected = render::read_png(golden);
  render::CompareResult r = render::compare_images(img, expected);
  if (!r.match) {
    const fs::path out = fs::temp_directory_path() / "skyisle_ui_snapshots";
    fs::create_directories(out);
    render::write_png((out / (name + ".actual.png")).string(), img);
    if (r.same_size) render::write_png((out / (name + ".diff.png")).string(), r.diff);
  }
  return r;
}

void open_editor(HeadlessUi& ui, const std::string& scenario) {
  ASSERT_TRUE(ui.app().editor.open(src(scenario))) << ui.app().editor.status;
  // The path shown in the toolbar would differ between checkouts.
  ui.app().editor.path = fs::path(scenario).filename().string();
  ui.app().editor.path_input = ui.app().editor.path;
  ui.app().editor.set_info("opened " + ui.app().editor.path);
}

class EditorShapeSnapshot : public ::testing::TestWithParam<const char*> {};

TEST_P(EditorShapeSnapshot, MatchesGolden) {
  HeadlessUi ui(kW, kH);
  open_editor(ui, std::string("scenarios/7v7_") + GetParam() + ".json");
  const render::CompareResult r = against_golden(settle(ui), std::string("editor_") + GetParam());
  EXPECT_TRUE(r.match) << r.summary();
}
INSTANTIATE_TEST_SUITE_P(Shapes, EditorShapeSnapshot, ::testing::Values("ellipse", "rectangle", "triangle"));

TEST(UiSnapshot, PolygonInspectorMatchesGolden) {
  HeadlessUi ui(kW, kH);
  open_editor(ui, "tests/ui/polygon_island.json");
  ui.app().editor.selected = 0;
  const render::CompareResult r = against_golden(settle(ui), "inspector_polygon");
  EXPECT_TRUE(r.match) << r.summary();
}

TEST(UiSnapshot, ReplayViewerMidBattleMatchesGolden) {
  HeadlessUi ui(kW, kH);
  const fs::path cwd = fs::current_path();
  fs::current_path(SKYISLE_SOURCE_DIR);   // a relative path: the same status text on every checkout
  const bool opened = ui.app().replay.open("tests/data/replays/render_battle_7v7.skyrep");
  fs::current_path(cwd);
  ASSERT_TRUE(opened) << ui.app().replay.status();
  ui.app().request_mode(Mode::Replay);
  ui.frame();
  const int mid = int(ui.app().replay.replay()->frames.size()) / 2;
  // Scrub through the second half of the approach so the trails are built.
  for (int f = std::max(0, mid - 40); f <= mid; ++f) {
    ui.app().replay.seek(f);
    ui.frame();
  }
  const render::CompareResult r = against_golden(settle(ui, 1), "replay_mid_battle");
  EXPECT_TRUE(r.match) << r.summary();
}

TEST(UiSnapshot, DashboardWithTwoRunsMatchesGolden) {
  HeadlessUi ui(kW, kH);
  const fs::path cwd = fs::current_path();
  fs::current_path(SKYISLE_SOURCE_DIR);   // relative run paths: the same text on every checkout
  ASSERT_TRUE(ui.app().dashboard.add_run("tests/data/runs/rainbow_7v7")) << ui.app().dashboard.status();
  ASSERT_TRUE(ui.app().dashboard.add_run("tests/data/runs/maddpg_7v7")) << ui.app().dashboard.status();
  fs::current_path(cwd);
  EXPECT_EQ(ui.app().dashboard.runs()[0].episode.size(), 40u);
  EXPECT_EQ(ui.app().dashboard.runs()[1].checkpoints.size(), 2u);
  ui.app().request_mode(Mode::Dashboard);
  const render::CompareResult r = against_golden(settle(ui), "dashboard_two_runs");
  EXPECT_TRUE(r.match) << r.summary();
}

// The snapshots must notice a colour change in a panel ...
TEST(UiSnapshot, ChangedStyleColourFailsTheSnapshot) {
  HeadlessUi ui(kW, kH);
  open_editor(ui, "scenarios/7v7_triangle.json");
  ui.style().Colors[ImGuiCol_WindowBg] = ImVec4(0.30f, 0.11f, 0.14f, 1.0f);   // a reddish panel background
  const render::CompareResult r = against_golden(settle(ui), "editor_triangle", false);
  EXPECT_FALSE(r.match) << r.summary();
  EXPECT_GT(r.fraction, 0.05);
}

// ... and a layout change.
TEST(UiSnapshot, ChangedLayoutFailsTheSnapshot) {
  HeadlessUi ui(kW, kH);
  open_editor(ui, "scenarios/7v7_triangle.json");
  ui.style().ItemSpacing = ImVec2(8.0f, 9.0f);
  const render::CompareResult r = against_golden(settle(ui), "editor_triangle", false);
  EXPECT_FALSE(r.match) << r.summary();
  EXPECT_GT(r.differing, 2000);
}

TEST(UiSnapshot, CorruptedReplayIsShownNotLoaded) {
  HeadlessUi ui(kW, kH);
  EXPECT_FALSE(ui.app().replay.open(src("tests/data/bad/malformed_json.json")));
  EXPECT_FALSE(ui.app().replay.loaded());
  EXPECT_NE(ui.app().replay.status().find("malformed_json.json"), std::string::npos) << ui.app().replay.status();
}

}  // namespace
}  // namespace skyisle::app::ui
