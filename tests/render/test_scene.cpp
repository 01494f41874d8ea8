// tests/render/test_scene.cpp — the scene builder without GL: what is drawn per
// unit, where it lands, and that concave islands are filled exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene.h"
#include "sim/scenario/geometry.h"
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

TEST_F(SceneTest, HudShowsTheHolderInItsColour) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  w.uavs[7 + 2].x = 400, w.uavs[7 + 2].y = 250;  // one blue fighter inside the objective
  w.capture_holder = 1;
  w.capture_progress = 0.5f;
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  size_t blue_textured = 0;
  for (const Vertex& v : list.vertices) blue_textured += (v.u >= 0 && v.rgba == palette.blue.packed());
  // "BLUE 7/7 shaped +7.0" (a live world: the shaping cannot be taken out),
  // "held by BLUE" and the gauge's "50%": three text runs in blue, 6 vertices per glyph.
  EXPECT_EQ(blue_textured, 6u * (std::string("BLUE7/7shaped+7.0").size() + std::string("heldbyBLUE").size() +
                                 std::string("50%").size()));
}

// The header's island line counts what the capture rule counts (sim/world/capture.h):
// alive units whose centre is inside the objective's outline.
TEST_F(SceneTest, PresenceCountsAliveUnitsInsideTheObjective) {
  sim::Scenario s = one_island_scenario();  // ellipse 160 x 100 at (400, 250)
  sim::WorldState w = battle_state();
  SceneBuilder b(s, palette, font);
  IslandPresence p = b.presence(view_of(w));
  EXPECT_TRUE(p.has_objective);
  EXPECT_EQ(p.inside[0], 0);
  EXPECT_EQ(p.inside[1], 0);
  w.uavs[0].x = 400, w.uavs[0].y = 250;
  w.uavs[1].x = 470, w.uavs[1].y = 255;      // inside near the east tip
  w.uavs[2].x = 470, w.uavs[2].y = 280;      // inside the box, outside the ellipse
  w.uavs[3].x = 390, w.uavs[3].y = 240;
  w.uavs[3].alive = false;                   // fallen inside: not counted
  w.uavs[7 + 4].x = 350, w.uavs[7 + 4].y = 270;
  p = b.presence(view_of(w));
  EXPECT_EQ(p.inside[0], 2);
  EXPECT_EQ(p.inside[1], 1);
  EXPECT_STREQ(b.hud_text(view_of(w)).island, "island: RED 2 inside, BLUE 1");

  sim::Scenario none = s;
  none.islands[0].objective = false;
  SceneBuilder nb(none, palette, font);
  EXPECT_FALSE(nb.presence(view_of(w)).has_objective);
  EXPECT_STREQ(nb.hud_text(view_of(w)).island, "no objective island");
}

TEST_F(SceneTest, HudStatusNamesWhoHoldsTheIsland) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  SceneBuilder b(s, palette, font);
  // Nobody inside, blue's progress left over: decaying, not "capture BLUE".
  w.capture_holder = 1;
  w.capture_progress = 0.01f;
  HudText h = b.hud_text(view_of(w));
  EXPECT_STREQ(h.status, "nobody holds, BLUE progress decaying");
  EXPECT_EQ(h.status_team, 1);
  // Red alone inside, red's progress rising.
  w.uavs[0].x = 400, w.uavs[0].y = 250;
  w.uavs[1].x = 410, w.uavs[1].y = 250;
  w.capture_holder = 0;
  w.capture_progress = 0.45f;
  h = b.hud_text(view_of(w));
  EXPECT_STREQ(h.island, "island: RED 2 inside, BLUE 0");
  EXPECT_STREQ(h.status, "held by RED");
  EXPECT_EQ(h.status_team, 0);
  EXPECT_FLOAT_EQ(h.gauge, 0.45f);
  // Red inside while blue's stored progress is undone first.
  w.capture_holder = 1;
  w.capture_progress = 0.3f;
  EXPECT_STREQ(b.hud_text(view_of(w)).status, "held by RED, undoing BLUE");
  // Both inside: frozen.
  w.uavs[7].x = 390, w.uavs[7].y = 250;
  w.contested = true;
  EXPECT_STREQ(b.hud_text(view_of(w)).status, "contested, BLUE progress frozen");
  // Captured, and the result on the last frame.
  w.contested = false;
  w.captured_by = 0;
  w.terminated = true;
  w.winner = 0;
  w.end_reason = sim::EndReason::Capture;
  h = b.hud_text(view_of(w));
  EXPECT_STREQ(h.status, "captured by RED");
  EXPECT_FLOAT_EQ(h.gauge, 1.0f);
  EXPECT_STREQ(h.result, "RED wins (capture) at step 42");
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.result_banners, 1);
}

TEST_F(SceneTest, HudNamesTheRewardItShows) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  SceneBuilder shaped(s, palette, font);
  ASSERT_TRUE(shaped.shaping());  // profile `mission` with approach/hold weights
  // Not followed from step 0 (a seek, a live world met mid-battle): the
  // recorded sums only, named as shaped.
  FrameView v = view_of(w);
  EXPECT_STREQ(shaped.hud_text(v).side[0], "RED 7/7 shaped +7.0");
  // Followed from step 0: the shaping is taken out. Nobody moves and nobody
  // holds, so each unit's shaping is (gamma - 1) * Phi and the table's part of
  // the 0.5 received per unit is 0.5 - (gamma - 1) * Phi.
  w.step = 0;
  shaped.observe(view_of(w));
  w.step = 1;
  w.reward.assign(w.uavs.size(), 0.5f);
  v = view_of(w);
  v.score[0] = v.score[1] = 3.5;
  shaped.observe(v);
  const HudText h = shaped.hud_text(v);
  EXPECT_NE(std::string(h.side[0]).find("RED 7/7 reward +"), std::string::npos) << h.side[0];
  EXPECT_NE(std::string(h.side[0]).find(" shaped +3.5"), std::string::npos) << h.side[0];
  EXPECT_EQ(std::string(h.side[0]).find("reward +3.5"), std::string::npos) << "shaping taken out: " << h.side[0];
  s.rewards.profile = sim::RewardProfile::Default;  // no shaping: the recorded reward is the table's
  SceneBuilder plain(s, palette, font);
  EXPECT_FALSE(plain.shaping());
  EXPECT_STREQ(plain.hud_text(v).side[1], "BLUE 7/7 reward +3.5");
}

// A captured island keeps its fill under the capturer's hatching, and that
// side's glyphs are drawn after it (on top), so they stay visible.
TEST_F(SceneTest, CapturedIslandIsHatchedUnderTheUnits) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  w.uavs[0].x = 400, w.uavs[0].y = 250;
  w.captured_by = 0;
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.hatched_islands, 1);
  const uint32_t fill = palette.objective_fill.packed(), red = palette.red.packed();
  const uint32_t stripe = palette.red.with_alpha(150).packed();
  const Camera cam = b.default_camera(640, 400);
  const PixelPoint c = cam.to_pixel({400, 250});
  size_t fills = 0, last_stripe = 0, last_red_body = 0;
  for (size_t i = 0; i < list.vertices.size(); ++i) {
    const Vertex& v = list.vertices[i];
    if (v.u >= 0) continue;
    fills += v.rgba == fill;
    if (v.rgba == stripe) last_stripe = i;
    // The red unit's glyph, around its pixel position (the island outline is far away).
    if (v.rgba == red && std::fabs(v.x - c.x) < 12 && std::fabs(v.y - c.y) < 12) last_red_body = i;
  }
  EXPECT_EQ(fills, b.island_triangles(0).size());  // the fill is the island's, not red
  EXPECT_GT(last_stripe, 0u);
  EXPECT_GT(last_red_body, last_stripe);
  w.captured_by = -1;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.hatched_islands, 0);
}

TEST_F(SceneTest, UnitLabelsOnlyWhenAsked) {
  sim::Scenario s = one_island_scenario();
  sim::WorldState w = battle_state();
  w.uavs[4].alive = false;  // a fallen unit keeps a (dimmed) label beside its cross
  SceneBuilder b(s, palette, font);
  DrawList list;
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.unit_labels, 0);
  const size_t plain = list.vertices.size();
  b.set_labels(true);
  b.build(view_of(w), b.default_camera(640, 400), list);
  EXPECT_EQ(list.stats.unit_labels, 14);
  // "R0".."F6" per side: 2 glyphs of 6 vertices and a plate of 6 per label.
  EXPECT_EQ(list.vertices.size(), plain + 14u * (2 * 6 + 6));
}

}  // namespace
}  // namespace skyisle::render
