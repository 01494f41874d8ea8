// app/ui/layout.h — fixed panel layout computed from the display size, so a frame
// depends only on the display size and the application state (reproducible
// headless snapshots; scripts can rely on where panels are).
#pragma once
#include <imgui.h>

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
struct MapView {
  ImVec2 origin;          // screen position of map (0, map_h) i.e. the top-left corner
  float scale = 1.0f;     // pixels per map unit
  sim::Vec2 map_size{800, 500};

  ImVec2 to_screen(sim::Vec2 p) const {
    return ImVec2(origin.x + float(p.x) * scale, origin.y + float(map_size.y - p.y) * scale);
  }
  sim::Vec2 to_map(ImVec2 s) const {
    return {double((s.x - origin.x) / scale), map_size.y - double((s.y - origin.y) / scale)};
  }
  // Fits the map into `avail` pixels at `at`; the scale is floored to a quarter
  // so that map coordinates land on whole pixels at common sizes (1.0 at 1600x900).
  static MapView fit(ImVec2 at, ImVec2 avail, sim::Vec2 map) {
    MapView v;
    v.map_size = map;
    float s = std::min(avail.x / float(map.x), avail.y / float(map.y));
    if (s >= 0.5f) s = std::floor(s * 4.0f) / 4.0f;
    v.scale = std::max(s, 0.05f);
    const float w = float(map.x) * v.scale, h = float(map.y) * v.scale;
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
