// app/ui/viewport.cpp — see viewport.h.
#include "app/ui/viewport.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "app/ui/widget_registry.h"
#include "render/palette.h"
#include "sim/scenario/geometry.h"

namespace skyisle::app::ui {
namespace {

// The arena itself (water, grid, islands, teams, border) takes its colours from
// render/'s palette (assets/palette.json), so the editor and the rendered
// frames show one map. The colours below mark editor state only.
constexpr ImU32 kSolid = IM_COL32(120, 104, 86, 255);     // solid terrain (crash on contact)
constexpr ImU32 kSelected = IM_COL32(255, 255, 255, 255);
constexpr ImU32 kInvalid = IM_COL32(255, 60, 60, 255);

ImU32 im_colour(render::Rgba c) { return IM_COL32(c.r, c.g, c.b, c.a); }

const render::Palette& palette() {
  static const render::Palette p = render::default_palette();  // immutable once parsed
  return p;
}

// Round to 0.1 u: mouse positions become short, stable JSON numbers.
double snap(double v) { return std::round(v * 10.0) / 10.0; }
sim::Vec2 snap(sim::Vec2 v) { return {snap(v.x), snap(v.y)}; }

float dist_px(ImVec2 a, ImVec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

void draw_polygon(ImDrawList* dl, const MapView& view, const sim::Polygon& outline, ImU32 fill, ImU32 line,
                  float thickness) {
  if (outline.size() < 2) return;
  ImVector<ImVec2> pts;
  pts.reserve(int(outline.size()));
  for (const sim::Vec2& p : outline) pts.push_back(view.to_screen(p));
  if (fill != 0 && sim::polygon_problem(outline).empty()) {
    for (const sim::Polygon& piece : sim::convex_pieces(outline)) {
      ImVector<ImVec2> q;
      for (const sim::Vec2& p : piece) q.push_back(view.to_screen(p));
      dl->AddConvexPolyFilled(q.Data, q.Size, fill);
    }
  }
  dl->AddPolyline(pts.Data, pts.Size, line, ImDrawFlags_Closed, thickness);
}

int island_under(const sim::Scenario& s, sim::Vec2 m) {
  for (int i = int(s.islands.size()) - 1; i >= 0; --i)
    if (sim::point_in_polygon(sim::island_outline(s.islands[size_t(i)]), m)) return i;
  return -1;
}

}  // namespace

sim::Vec2 rotate_handle_position(const sim::Island& is) {
  // Along the island's local +y, a little outside its half height.
  const double r = is.size.y * 0.5 + 20.0;
  return {is.center.x - std::sin(is.rotation) * r, is.center.y + std::cos(is.rotation) * r};
}

void draw_arena(ImDrawList* dl, const MapView& view, const sim::Scenario& s, int selected) {
  const render::Palette& P = palette();
  const ImVec2 a = view.to_screen({0, view.map_size.y}), b = view.to_screen({view.map_size.x, 0});
  dl->AddRectFilled(a, b, im_colour(P.water));
  // Grid as in rendered frames, but never denser than one line per 4 pixels, over
  // the shown map only (MapView): at most a quarter of the canvas pixels in lines.
  double spacing = std::max<double>(P.grid_spacing_u, 1.0);
  while (spacing * view.scale < 4.0) spacing *= 10.0;
  const sim::Vec2 shown = view.map_size;
  for (double x = spacing; x < shown.x; x += spacing)
    dl->AddLine(view.to_screen({x, 0}), view.to_screen({x, shown.y}), im_colour(P.grid));
  for (double y = spacing; y < shown.y; y += spacing)
    dl->AddLine(view.to_screen({0, y}), view.to_screen({shown.x, y}), im_colour(P.grid));
  for (size_t i = 0; i < s.islands.size(); ++i) {
    const sim::Island& is = s.islands[i];
    const sim::Polygon outline = sim::island_outline(is);
    const bool bad = !sim::polygon_problem(outline).empty();
    const ImU32 fill = is.objective ? im_colour(P.objective_fill) : is.solid ? kSolid : im_colour(P.island_fill);
    const ImU32 line = im_colour(is.objective ? P.objective_outline : P.island_outline);
    const bool sel = int(i) == selected;
    draw_polygon(dl, view, outline, fill, bad ? kInvalid : sel ? kSelected : line, sel ? 3.0f : 1.5f);
    // A polygon has no centre field: its label goes at the outline's centroid.
    const ImVec2 c = view.to_screen(is.shape == sim::IslandShape::Polygon && !outline.empty() ? sim::centroid(outline)
                                                                                                : is.center);
    const std::string label = is.name.empty() ? "island " + std::to_string(i) : is.name;
    const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
    dl->AddText(ImVec2(c.x - ts.x * 0.5f, c.y - ts.y * 0.5f), IM_COL32(20, 20, 20, 255), label.c_str());
    if (is.objective)
      dl->AddCircle(c, 10.0f * view.scale, im_colour(P.contested), 24, 2.0f);
  }
  for (int t = 0; t < 2; ++t) {
    const sim::Vec2 sc = s.spawn_center(t);
    const ImU32 team = im_colour(P.team(t));
    dl->AddCircle(view.to_screen(sc), MapView::clamp_px(float(s.team(t).spawn_radius) * view.scale), team, 32, 2.0f);
    const std::string n = (t == 0 ? "red " : "blue ") + std::to_string(s.team(t).size);
    dl->AddText(view.to_screen({sc.x - 12, sc.y + 6}), team, n.c_str());
  }
  dl->AddRect(a, b, im_colour(P.map_border), 0.0f, 0, 2.0f);
}

namespace {

// The mouse on the canvas this frame: in screen pixels and in map units.
struct CanvasMouse {
  ImVec2 screen;
  sim::Vec2 map;
};

// Handles of the selected island.
void draw_selection_handles(const EditorState& ed, const MapView& view, ImDrawList* dl) {
  const sim::Scenario& s = ed.scenario;
  const bool sel_ok = ed.selected >= 0 && ed.selected < int(s.islands.size());
  if (sel_ok && !ed.placing_polygon) {
    const sim::Island& is = s.islands[size_t(ed.selected)];
    if (is.shape == sim::IslandShape::Polygon)
      for (const sim::Vec2& v : is.vertices) {
        const ImVec2 p = view.to_screen(v);
        dl->AddRectFilled(ImVec2(p.x - 4, p.y - 4), ImVec2(p.x + 4, p.y + 4), kSelected);
      }
    else {
      const ImVec2 c = view.to_screen(is.center), h = view.to_screen(rotate_handle_position(is));
      dl->AddLine(c, h, kSelected);
      dl->AddCircleFilled(h, kHandleRadiusPx, IM_COL32(255, 200, 60, 255));
    }
  }
}

// Mouse press on the canvas: place a polygon vertex, grab a handle, or select.
void on_canvas_press(EditorState& ed, ViewportDrag& drag, const MapView& view, const CanvasMouse& cm) {
  sim::Scenario& s = ed.scenario;
  const ImVec2 mouse = cm.screen;
  const sim::Vec2 m = cm.map;
  const bool sel_ok = ed.selected >= 0 && ed.selected < int(s.islands.size());
  {
    if (ed.placing_polygon) {
      if (ed.polygon_draft.size() >= 3 && dist_px(mouse, view.to_screen(ed.polygon_draft.front())) <= 8.0f)
        ed.finish_polygon();
      else
        ed.polygon_draft.push_back(snap(m));
    } else {
      drag = ViewportDrag{};
      if (sel_ok) {
        const sim::Island& is = s.islands[size_t(ed.selected)];
        if (is.shape == sim::IslandShape::Polygon) {
          for (size_t v = 0; v < is.vertices.size(); ++v)
            if (dist_px(mouse, view.to_screen(is.vertices[v])) <= kHandleRadiusPx + 1) {
              drag.kind = ViewportDrag::Kind::Vertex;
              drag.vertex = int(v);
              break;
            }
        } else if (dist_px(mouse, view.to_screen(rotate_handle_position(is))) <= kHandleRadiusPx + 1) {
          drag.kind = ViewportDrag::Kind::Rotate;
        }
        if (drag.kind != ViewportDrag::Kind::None) drag.island = ed.selected;
      }
      if (drag.kind == ViewportDrag::Kind::None) {
        ed.selected = island_under(s, m);
        if (ed.selected >= 0) {
          drag.kind = ViewportDrag::Kind::Move;
          drag.island = ed.selected;
        }
      }
      if (drag.island >= 0) {
        drag.before = s.islands[size_t(drag.island)];
        drag.start_map = m;
      }
    }
  }

}

// Dragging: the island follows the mouse from its state at the press.
void on_canvas_drag(EditorState& ed, const ViewportDrag& drag, const MapView& view, ImDrawList* dl,
                    const CanvasMouse& cm) {
  sim::Scenario& s = ed.scenario;
  const ImVec2 mouse = cm.screen;
  const sim::Vec2 m = cm.map;
  {
    sim::Island& is = s.islands[size_t(drag.island)];
    const sim::Vec2 d = snap(m - drag.start_map);
    switch (drag.kind) {
      case ViewportDrag::Kind::Move:
        is.center = snap(drag.before.center + d);
        for (size_t v = 0; v < is.vertices.size(); ++v) is.vertices[v] = snap(drag.before.vertices[v] + d);
        break;
      case ViewportDrag::Kind::Rotate: {
        const double a = std::atan2(m.y - is.center.y, m.x - is.center.x) - sim::kPi / 2.0;
        is.rotation = sim::deg_to_rad(std::round(sim::rad_to_deg(sim::wrap_angle(a))));   // 1 degree steps
        break;
      }
      case ViewportDrag::Kind::Vertex:
        is.vertices[size_t(drag.vertex)] = snap(drag.before.vertices[size_t(drag.vertex)] + d);
        break;
      case ViewportDrag::Kind::None: break;
    }
    if (drag.kind == ViewportDrag::Kind::Vertex) {
      const std::string why = sim::polygon_problem(is.vertices);
      if (!why.empty()) {
        draw_polygon(dl, view, is.vertices, 0, kInvalid, 3.0f);
        dl->AddText(ImVec2(mouse.x + 12, mouse.y), kInvalid, why.c_str());
      }
    }
  }
}

// Release: accept the edit as one undo step, or reject an impossible polygon.
void on_canvas_release(EditorState& ed, ViewportDrag& drag) {
  sim::Scenario& s = ed.scenario;
  {
    sim::Island& is = s.islands[size_t(drag.island)];
    if (drag.kind == ViewportDrag::Kind::Vertex) {
      const std::string why = sim::polygon_problem(is.vertices);
      if (!why.empty()) {
        is = drag.before;
        ed.set_error("islands[" + std::to_string(drag.island) + "].vertices[" + std::to_string(drag.vertex) +
                     "]: drag rejected: " + why);
      } else {
        refresh_polygon_bounds(is);
      }
    }
    ed.commit();
    drag = ViewportDrag{};
  }

}

// The polygon being placed.
void draw_polygon_draft(const EditorState& ed, const MapView& view, ImDrawList* dl, const CanvasMouse& cm,
                        bool hovered) {
  const ImVec2 mouse = cm.screen;
  {
    for (size_t i = 0; i < ed.polygon_draft.size(); ++i) {
      const ImVec2 p = view.to_screen(ed.polygon_draft[i]);
      dl->AddCircleFilled(p, 4.0f, kSelected);
      if (i > 0) dl->AddLine(view.to_screen(ed.polygon_draft[i - 1]), p, kSelected, 2.0f);
    }
    if (hovered) dl->AddLine(view.to_screen(ed.polygon_draft.back()), mouse, IM_COL32(255, 255, 255, 120), 1.0f);
  }
}

// Below the canvas: the mouse's map position and the scale, and the placement hint.
void draw_viewport_status(const EditorState& ed, const MapView& view, const ImVec2& canvas, const CanvasMouse& cm,
                          bool hovered) {
  const sim::Vec2 m = cm.map;
  ImGui::SetCursorScreenPos(ImVec2(view.origin.x, view.origin.y + canvas.y + 4));
  char buf[160];
  if (hovered)
    std::snprintf(buf, sizeof buf, "map (%.1f, %.1f)   scale %.2f px/u", m.x, m.y, double(view.scale));
  else
    std::snprintf(buf, sizeof buf, "scale %.2f px/u", double(view.scale));
  ImGui::TextUnformatted(buf);
  if (ed.placing_polygon) {
    ImGui::SameLine();
    ui_text("Placement hint", "  placing polygon: click to add vertices, click the first one or Finish to close");
  }
}

}  // namespace

void draw_editor_viewport(EditorState& ed, ViewportDrag& drag, const Layout& layout) {
  place_window(layout.viewport);
  ImGui::Begin("Viewport", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  sim::Scenario& s = ed.scenario;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const MapView view = MapView::fit(ImGui::GetCursorScreenPos(), ImVec2(avail.x, avail.y - 22.0f), s.map_size);
  ImGui::SetCursorScreenPos(view.origin);
  const ImVec2 canvas = view.canvas_size();
  ImGui::InvisibleButton("Arena canvas", canvas);
  track_item("Arena canvas", WidgetKind::Canvas);
  const bool hovered = ImGui::IsItemHovered();
  const CanvasMouse cm{ImGui::GetIO().MousePos, view.to_map(ImGui::GetIO().MousePos)};
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(view.origin, ImVec2(view.origin.x + canvas.x, view.origin.y + canvas.y), true);
  draw_arena(dl, view, s, ed.selected);
  draw_selection_handles(ed, view, dl);
  if (ImGui::IsItemActivated()) on_canvas_press(ed, drag, view, cm);
  const bool drag_live = drag.kind != ViewportDrag::Kind::None && drag.island >= 0 && drag.island < int(s.islands.size());
  if (drag_live && ImGui::IsItemActive()) on_canvas_drag(ed, drag, view, dl, cm);
  if (drag_live && ImGui::IsItemDeactivated()) on_canvas_release(ed, drag);
  if (ed.placing_polygon && !ed.polygon_draft.empty()) draw_polygon_draft(ed, view, dl, cm, hovered);
  dl->PopClipRect();
  draw_viewport_status(ed, view, canvas, cm, hovered);
  ImGui::End();
}

}  // namespace skyisle::app::ui
