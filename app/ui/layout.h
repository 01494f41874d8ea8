// app/ui/layout.h — fixed panel layout computed from the display size, so a frame
// depends only on the display size and the application state (reproducible
// headless snapshots; scripts can rely on where panels are).
#pragma once
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "sim/world/types.h"

namespace skyisle::app::ui {

struct Rect {
  ImVec2 pos, size;
};

struct Layout {
  Rect toolbar, left_top, left_bottom, right, viewport, bottom;

  static Layout compute(ImVec2 display) {
    Layout l;
    const float top = 62.0f, left_w = 360.0f, right_w = 420.0f, bottom_h = 170.0f;
    const float mid_w = std::max(200.0f, display.x - left_w - right_w);
    const float body_h = display.y - top;
    l.toolbar = {{0, 0}, {display.x, top}};
    l.left_top = {{0, top}, {left_w, body_h * 0.42f}};
    l.left_bottom = {{0, top + body_h * 0.42f}, {left_w, body_h * 0.58f}};
    l.right = {{display.x - right_w, top}, {right_w, body_h}};
    l.viewport = {{left_w, top}, {mid_w, body_h - bottom_h}};
    l.bottom = {{left_w, display.y - bottom_h}, {mid_w, bottom_h}};
    return l;
  }
};

// Map units <-> screen pixels for the arena canvas (map y is up, screen y down).
// The editor opens scenarios that failed validation so they can be mended
// (tests/ui/README.md "Scenarios that fail validation"), so the view never
// trusts the numbers it is given: it shows at most kMaxViewSide map units a side
// and at least kMinViewSide, and keeps every screen coordinate within kMaxScreenPx. A map 1e39 or 1e-300 wide,
// an island at 1e300 or a spawn radius of 1e30 then draw as a clamped view (the
// Problems panel names the field) instead of infinite sizes that ImGui asserts
// on or a grid of billions of lines.
struct MapView {
  static constexpr double kMinViewSide = 1.0;      // u; the valid range is 50..20000 (sim/scenario/scenario_fields.cpp)
  static constexpr double kMaxViewSide = 20000.0;  // u
  static constexpr float kMaxScreenPx = 1e7f;      // far off any display, still exact to a pixel in float

  ImVec2 origin;          // screen position of map (0, map_h) i.e. the top-left corner
  float scale = 1.0f;     // pixels per map unit
  sim::Vec2 map_size{800, 500};  // the part of the map shown: the map itself when it is in range

  // One side of the shown map: `side` within [kMinViewSide, kMaxViewSide]
  // (infinity the largest, NaN and negatives the smallest).
  static double view_side(double side) {
    if (!(side >= kMinViewSide)) return kMinViewSide;
    return std::min(side, kMaxViewSide);
  }
  static sim::Vec2 view_extent(sim::Vec2 map) { return {view_side(map.x), view_side(map.y)}; }
  // A pixel coordinate or length held within +-kMaxScreenPx (NaN goes to the low end).
  static float clamp_px(float v) { return std::fmin(std::fmax(v, -kMaxScreenPx), kMaxScreenPx); }

  ImVec2 to_screen(sim::Vec2 p) const {
    return ImVec2(clamp_px(origin.x + float(p.x) * scale), clamp_px(origin.y + float(map_size.y - p.y) * scale));
  }
  sim::Vec2 to_map(ImVec2 s) const {
    return {double((s.x - origin.x) / scale), map_size.y - double((s.y - origin.y) / scale)};
  }
  // The canvas in pixels: the shown map at `scale`, at least one pixel a side.
  ImVec2 canvas_size() const {
    return ImVec2(std::max(1.0f, float(map_size.x) * scale), std::max(1.0f, float(map_size.y) * scale));
  }
  // Fits the map into `avail` pixels at `at`; the scale is floored to a quarter
  // so that map coordinates land on whole pixels at common sizes (1.0 at 1600x900).
  static MapView fit(ImVec2 at, ImVec2 avail, sim::Vec2 map) {
    MapView v;
    v.map_size = view_extent(map);
    // A window too small for its panels leaves no room: fit into one pixel then.
    const float ax = std::max(avail.x, 1.0f), ay = std::max(avail.y, 1.0f);
    float s = std::min(ax / float(v.map_size.x), ay / float(v.map_size.y));
    if (s >= 0.5f) s = std::floor(s * 4.0f) / 4.0f;
    v.scale = std::max(s, 0.01f);  // 20000 u still fit the 200 px of the narrowest viewport
    const float w = float(v.map_size.x) * v.scale, h = float(v.map_size.y) * v.scale;
    v.origin = ImVec2(std::floor(at.x + (avail.x - w) * 0.5f), std::floor(at.y + (avail.y - h) * 0.5f));
    return v;
  }
};

inline void place_window(const Rect& r) {
  ImGui::SetNextWindowPos(r.pos, ImGuiCond_Always);
  ImGui::SetNextWindowSize(r.size, ImGuiCond_Always);
}
constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

}  // namespace skyisle::app::ui
