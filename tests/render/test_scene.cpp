// tests/render/test_scene.cpp — the scene builder without GL: what is drawn per
// unit, where it lands, and that concave islands are filled exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene.h"
#include "sim/geometry.h"
#include "tests/render/fixtures.h"

namespace skyisle::render {
namespace {

using testing::battle_state;
using testing::one_island_scenario;

double triangles_area(const std::vector<sim::Vec2>& t) {
  double a = 0;
  for (size_t i = 0; i + 2 < t.size(); i += 3) a += 0.5 * std::fabs(sim::cross(t[i + 1] - t[i], t[i + 2] - t[i]));
  return a;
}

struct SceneTest : ::testing::Test {
  FontAtlas font;
  Palette palette = default_palette();
};

TEST_F(SceneTest, OneGlyphAndHpBarPerAliveUavAndAMarkerPerDeadOne) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  w.uavs[3].alive = false;       // red fighter down
  w.uavs[7 + 0].alive = false;   // blue recon down
  w.uavs[7 + 5].alive = false;
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(1280, 720), list);
  EXPECT_EQ(list.stats.uav_glyphs, 11);
  EXPECT_EQ(list.stats.hp_bars, 11);
  EXPECT_EQ(list.stats.kill_markers, 3);
  EXPECT_EQ(list.stats.radar_circles, 11);
  EXPECT_EQ(list.stats.island_fills, 1);
  EXPECT_EQ(list.stats.capture_rings, 1);
  EXPECT_EQ(list.vertices.size() % 3, 0u);
  EXPECT_GT(list.stats.text_items, 3);  // step, two sides, capture
}

TEST_F(SceneTest, JamSectorsShotsAndFlashesComeFromStateAndEvents) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  w.uavs[2].jammer = 3;                                 // red fighter spot-jams
  w.uavs[7 + 4].jammer = s.ew.frequencies + 1;          // blue fighter barrage
  w.uavs[1].jammer = 2;                                 // a recon has no jammer: ignored
  w.events.push_back({sim::EventType::Shot, 0, 2, 4, 0});
  w.events.push_back({sim::EventType::Hit, 0, 2, 4, 100});
  w.events.push_back({sim::EventType::Shot, 1, 6, 5, 0});
  w.events.push_back({sim::EventType::Detect, 1, 6, 5, 0});
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.jam_sectors, 2);
  EXPECT_EQ(list.stats.shot_lines, 2);
  EXPECT_EQ(list.stats.hit_flashes, 1);
}

TEST_F(SceneTest, DetectionLinksNeedTheTeamPictureAndRadarRange) {
  sim::Scenario s = one_island_scenario(3);
  sim::WorldState w = battle_state(3);
  // Red 0 (recon, range 100) at (250,100); blue 0 at (550,100): out of range.
  w.uavs[3].x = 320;  // blue 0 now 70 u from red 0
  w.uavs[1].radar = 0;  // red 1 (83 u away, range 100) would see it too
  w.tracks[0][0].seen = true;
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.detect_links, 1);  // red 0 -> blue 0 only
  w.tracks[0][0].seen = false;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.detect_links, 0);
}

TEST_F(SceneTest, TrailsGrowWithConsecutiveStepsAndRestartOnAJump) {
  sim::Scenario s = one_island_scenario(2);
  sim::WorldState w = battle_state(2);
  SceneBuilder b(s, palette, font);
  DrawList list;
  for (int k = 0; k < 5; ++k) {
    w.step = k;
    for (auto& u : w.uavs) u.x += 3;
    b.observe(view_of(w));
  }
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.trail_segments, 4 * 4);  // 4 uavs x 4 segments
  int len = int(palette.trail_length);
  for (int k = 5; k < 5 + 3 * len; ++k) {
    w.step = k;
    for (auto& u : w.uavs) u.x += 1;
    b.observe(view_of(w));
  }
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.trail_segments, 4 * (len - 1));  // capped at trail_length positions
  w.step = 1000;  // seek
  b.observe(view_of(w));
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.trail_segments, 0);
}

TEST_F(SceneTest, ConcaveIslandTessellationCoversExactlyItsArea) {
  std::vector<sim::Vec2> l = {{100, 100}, {200, 100}, {200, 150}, {150, 150}, {150, 200}, {100, 200}};
  auto tris = tessellate_polygon(l);
  EXPECT_EQ(tris.size(), 3u * 4u);  // n - 2 triangles for a simple hexagon
  EXPECT_NEAR(triangles_area(tris), 7500.0, 1e-6);
  // The notch (175,175) must not be covered by any triangle.
  for (size_t i = 0; i + 2 < tris.size(); i += 3) {
    sim::Polygon t = {tris[i], tris[i + 1], tris[i + 2]};
    if (sim::signed_area(t) < 0) std::swap(t[1], t[2]);
    EXPECT_FALSE(sim::point_in_polygon(t, {175, 175}));
  }
  // A star with 5 reflex vertices, through the builder and island_outline.
  sim::Scenario s = one_island_scenario();
  sim::Island star;
  star.shape = sim::IslandShape::Polygon;
  for (int k = 0; k < 10; ++k) {
    double r = k % 2 == 0 ? 80 : 35, a = sim::kPi / 2 + k * sim::kPi / 5;
    star.vertices.push_back({600 + r * std::cos(a), 300 + r * std::sin(a)});
  }
  s.islands.push_back(star);
  s.islands.push_back(testing::l_island());
  SceneBuilder b(s, palette, font);
  EXPECT_NEAR(triangles_area(b.island_triangles(1)), std::fabs(sim::signed_area(b.island_outline(1))), 1e-6);
  EXPECT_NEAR(triangles_area(b.island_triangles(2)), 7500.0, 1e-6);
  EXPECT_EQ(b.island_triangles(1).size(), 3u * 8u);
}

TEST_F(SceneTest, GlyphsLandWhereTheCameraPutsTheUav) {
  sim::Scenario s = one_island_scenario(1);
  sim::WorldState w = battle_state(1);
  w.uavs[0].x = 100, w.uavs[0].y = 100, w.uavs[0].heading = 0;  // red recon pointing +x
  w.uavs[0].radar = 0;
  w.uavs[1].alive = false;
  SceneBuilder b(s, palette, font);
  Camera cam = b.default_camera(1280, 720);
  DrawList list;
  b.build(view_of(w), cam, list);
  PixelPoint c = cam.to_pixel({100, 100});
  // Find the red glyph: its rightmost vertex is the nose, straight to the right of c.
  uint32_t red = palette.red.packed();
  float max_x = -1, nose_y = 0;
  for (const Vertex& v : list.vertices)
    if (v.rgba == red && v.x > max_x && std::fabs(v.y - c.y) < 20) max_x = v.x, nose_y = v.y;
  float half = palette.uav_glyph * b.ui_scale(720) * 0.5f;
  EXPECT_NEAR(max_x, c.x + half, 1e-3);
  EXPECT_NEAR(nose_y, c.y, 1e-3);
}

TEST_F(SceneTest, HudShowsTheCaptureInTheHoldersColour) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  w.capture_holder = 1;
  w.capture_progress = 0.5f;
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  size_t blue_textured = 0;
  for (const Vertex& v : list.vertices) blue_textured += (v.u >= 0 && v.rgba == palette.blue.packed());
  // "BLUE 7/7 +7.0" and "capture BLUE 50%": two text runs in blue, 6 vertices per glyph.
  EXPECT_EQ(blue_textured, 6u * (std::string("BLUE7/7+7.0").size() + std::string("captureBLUE50%").size()));
}

}  // namespace
}  // namespace skyisle::render
