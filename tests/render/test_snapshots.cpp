// tests/render/test_snapshots.cpp — golden-image tests (tests/golden/). Every
// golden comes from a committed fixture (a .skyrep replay or a scenario JSON's
// initial state), never a live battle. On a mismatch the actual and diff images
// are written under the build dir and their paths printed.
// Regenerate: SKYISLE_UPDATE_GOLDENS=1 ctest -R Snapshot (or run render_tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "render/image_compare.h"
#include "render/png_writer.h"
#include "render/replay_renderer.h"
#include "sim/recording/recording.h"

namespace skyisle::render {
namespace {

namespace fs = std::filesystem;
constexpr int kW = 640, kH = 400;

bool updating() {
  const char* v = std::getenv("SKYISLE_UPDATE_GOLDENS");
  return v && std::string(v) == "1";
}

sim::Scenario scenario(const std::string& path) {
  sim::ScenarioLoad l = sim::load_scenario_file(path);
  if (!l.scenario) throw std::runtime_error(path + ": does not load");
  return *l.scenario;
}

const sim::Recording& battle() {
  static const sim::Recording r = sim::read_recording(std::string(SKYISLE_TEST_DATA) + "/replays/render_battle_7v7.skyrep");
  return r;
}

// The first frame with a missile shot while some fighter jams (deterministic
// for the committed fixture).
int shot_and_jam_frame(const sim::Recording& r) {
  for (size_t i = 0; i < r.frames.size(); ++i) {
    bool shot = false, jam = false;
    for (const auto& e : r.frames[i].events) shot |= e.type == sim::EventType::Shot;
    for (const auto& u : r.frames[i].uavs) jam |= u.alive && u.jammer > 0;
    if (shot && jam) return int(i);
  }
  return -1;
}

CompareResult compare_with(const std::string& name, const Image& actual) {
  return compare_images(actual, read_png(std::string(SKYISLE_GOLDEN_DIR) + "/" + name + ".png"));
}

void check_golden(const std::string& name, const Image& actual) {
  std::string golden = std::string(SKYISLE_GOLDEN_DIR) + "/" + name + ".png";
  if (updating()) {
    write_png(golden, actual);
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " missing: run with SKYISLE_UPDATE_GOLDENS=1";
  CompareResult r = compare_images(actual, read_png(golden));
  if (!r.match) {
    std::string dir = std::string(SKYISLE_TEST_OUTPUT) + "/snapshots";
    fs::create_directories(dir);
    write_png(dir + "/" + name + ".actual.png", actual);
    if (r.same_size) write_png(dir + "/" + name + ".diff.png", r.diff);
    ADD_FAILURE() << name << ": " << r.summary() << "\n  actual: " << dir << "/" << name
                  << ".actual.png\n  diff:   " << dir << "/" << name << ".diff.png";
  }
}

Image initial(const std::string& file, const Palette& p = default_palette()) {
  return render_initial_state(scenario(file), 1, kW, kH, std::nullopt, p);
}

TEST(Snapshot, InitialEllipse) { check_golden("initial_7v7_ellipse", initial(std::string(SKYISLE_SCENARIO_DIR) + "/7v7_ellipse.json")); }
TEST(Snapshot, InitialRectangle) { check_golden("initial_7v7_rectangle", initial(std::string(SKYISLE_SCENARIO_DIR) + "/7v7_rectangle.json")); }
TEST(Snapshot, InitialTriangle) { check_golden("initial_7v7_triangle", initial(std::string(SKYISLE_SCENARIO_DIR) + "/7v7_triangle.json")); }
TEST(Snapshot, ConcavePolygonIsland) { check_golden("concave_island", initial(std::string(SKYISLE_TEST_DATA) + "/render/concave_island.json")); }

TEST(Snapshot, MidBattleShotsAndJamming) {
  int i = shot_and_jam_frame(battle());
  ASSERT_GE(i, 0) << "fixture has no frame with a shot while jamming";
  check_golden("mid_battle_shots_jamming", render_replay_frame(battle(), i, kW, kH));
}

TEST(Snapshot, ZoomedView) {
  int i = shot_and_jam_frame(battle());
  ASSERT_GE(i, 0);
  check_golden("zoomed_battle", render_replay_frame(battle(), i, kW, kH, Region{250, 120, 300, 260}));
}

TEST(Snapshot, CaptureInProgress) {
  sim::Recording r = sim::read_recording(std::string(SKYISLE_TEST_DATA) + "/replays/render_capture_7v7.skyrep");
  const sim::RecordingFrame& last = r.frames.back();
  ASSERT_EQ(last.capture_holder, 0);
  ASSERT_GT(last.capture_progress, 0.2f);
  ASSERT_LT(last.capture_progress, 1.0f);
  check_golden("capture_in_progress", render_replay_frame(r, int(r.frames.size()) - 1, kW, kH));
}

const sim::Recording& won_capture() {
  static const sim::Recording r = sim::read_recording(std::string(SKYISLE_TEST_DATA) + "/render/capture_5v5.skyrep");
  return r;
}
const Region kIsland5v5{300, 170, 240, 170};  // the objective of 5v5_rectangle and around it

// The capture's last frame, zoomed: the island hatched in red, red's five
// units visible on it, the result banner.
TEST(Snapshot, CapturedIslandKeepsTheCapturersUnitsVisible) {
  const sim::Recording& r = won_capture();
  ASSERT_EQ(r.frames.back().captured_by, 0);
  check_golden("captured_island_units", render_replay_frame(r, int(r.frames.size()) - 1, kW, kH, kIsland5v5));
}

// `render --every 5` on a battle of 283 steps: the last PNG is the final frame
// with the result banner, not step 280.
TEST(Snapshot, FinalFrameWithItsBannerUnderEvery) {
  const sim::Recording& r = won_capture();
  RenderOptions o;
  o.width = kW, o.height = kH, o.every = 5, o.from = 250;
  o.frames_dir = std::string(SKYISLE_TEST_OUTPUT) + "/final_every5";
  fs::remove_all(o.frames_dir);
  render_replay_to_frames(r, o);
  const Image last = read_png(o.frames_dir + "/frame_000283.png");
  check_golden("final_frame_every5", last);
  if (updating()) return;
  // The frame before differs (no banner, progress short of full).
  EXPECT_FALSE(compare_with("final_frame_every5", read_png(o.frames_dir + "/frame_000280.png")).match);
}

// The header strip alone (so the tolerance is a fraction of the text): red
// holding the island mid-capture, units inside per side, gauge, named rewards.
Image hud_strip(const Image& frame) {
  const int h = int(default_palette().hud_height * std::max(default_palette().min_ui_scale, float(frame.height) / 720.0f));
  Image out(frame.width, h);
  std::copy(frame.rgba.begin(), frame.rgba.begin() + ptrdiff_t(size_t(frame.width) * size_t(h) * 4), out.rgba.begin());
  return out;
}

TEST(Snapshot, HeaderNamesTheHolder) {
  const sim::Recording& r = won_capture();
  const sim::RecordingFrame& f = r.frames[150];
  ASSERT_EQ(f.capture_holder, 0);
  ASSERT_GT(f.capture_progress, 0.3f);
  check_golden("header_holder_line", hud_strip(render_replay_frame(r, 150, kW, kH)));
  if (updating()) return;
  // One more step of progress or a unit more inside changes it.
  EXPECT_FALSE(compare_with("header_holder_line", hud_strip(render_replay_frame(r, 160, kW, kH))).match);
}

TEST(Snapshot, UnitLabels) {
  int i = shot_and_jam_frame(battle());
  ASSERT_GE(i, 0);
  const Region fight{250, 120, 300, 260};
  check_golden("unit_labels", render_replay_frame(battle(), i, kW, kH, fight, default_palette(), true));
  if (updating()) return;
  EXPECT_FALSE(compare_with("unit_labels", render_replay_frame(battle(), i, kW, kH, fight)).match)
      << "labels off must not match the labelled golden";
}

// The goldens are sensitive: changing a palette colour makes the snapshots fail.
TEST(Snapshot, ChangingAPaletteColourFailsTheComparison) {
  if (updating()) GTEST_SKIP() << "updating goldens";
  const std::string file = std::string(SKYISLE_SCENARIO_DIR) + "/7v7_ellipse.json";
  ASSERT_TRUE(compare_with("initial_7v7_ellipse", initial(file)).match);
  for (const char* key : {"water", "red", "blue", "objective_fill", "hud_text"}) {
    auto j = nlohmann::json::parse(default_palette_json());
    j["colors"][key] = "#30ff30";
    Image changed = initial(file, parse_palette(j.dump(), "modified palette"));
    CompareResult r = compare_with("initial_7v7_ellipse", changed);
    EXPECT_FALSE(r.match) << key << ": " << r.summary();
  }
}

}  // namespace
}  // namespace skyisle::render
