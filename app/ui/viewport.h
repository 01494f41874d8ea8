// app/ui/viewport.h — the arena canvas under the panels: islands, spawn zones and
// the editor's mouse tools (select, move, rotate, polygon vertex handles, polygon
// placement). Drawn with ImGui's draw list inside the Viewport window, so every
// mouse event reaches ImGui first and the canvas only reacts to what ImGui hands
// its item (ImGui's WantCaptureMouse discipline: a widget over the canvas gets
// the click, never both).
#pragma once
#include <imgui.h>

#include "app/ui/editor_state.h"
#include "app/ui/layout.h"

namespace skyisle::app::ui {

// A mouse drag in progress on the canvas: interaction state, not a copy of the
// scenario — `before` is only kept to restore a rejected edit.
struct ViewportDrag {
  enum class Kind : uint8_t { None, Move, Rotate, Vertex } kind = Kind::None;
  int island = -1, vertex = -1;
  sim::Island before;
  sim::Vec2 start_map;
};

// Water, grid, islands (filled through their convex pieces, outlined, the
// objective marked) and both spawn zones.
void draw_arena(ImDrawList* dl, const MapView& view, const sim::Scenario& s, int selected);
// The editor's Viewport window (moving/rotating by mouse, vertex handles).
void draw_editor_viewport(EditorState& ed, ViewportDrag& drag, const Layout& layout);

// Handle geometry shared by drawing and hit-testing.
sim::Vec2 rotate_handle_position(const sim::Island& is);
constexpr float kHandleRadiusPx = 6.0f;

}  // namespace skyisle::app::ui
