// app/ui/editor_panels.cpp — see editor_panels.h. Every widget edits the scenario
// in place (no mirrors); EditorState::touch revalidates live and the undo
// snapshot is taken when the edit finishes.
#include "app/ui/editor_panels.h"

#include <cstdio>
#include <string>
#include <type_traits>
#include <variant>

#include "app/ui/widget_registry.h"
#include "sim/scenario/geometry.h"
#include "sim/scenario/scenario_fields.h"

namespace skyisle::app::ui {
namespace {

const ImVec4 kErrorColour(1.0f, 0.42f, 0.38f, 1.0f);
const ImVec4 kOkColour(0.55f, 0.85f, 0.45f, 1.0f);
const ImVec4 kDefaultColour(0.55f, 0.58f, 0.62f, 1.0f);


// One row of a parameter table: name, value widget, default (the editor shows
// every parameter with its default). The widget label is the JSON path.
void default_cell(const std::string& text) {
  ImGui::TableNextColumn();
  ImGui::TextColored(kDefaultColour, "%s", text.c_str());
}

std::string fmt_num(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void row_double(EditorState& ed, const char* path, double& v, double def) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  if (ui_input_double((std::string("##") + path).c_str(), &v, "%g")) ed.touch();
  track_item(path, WidgetKind::Input, fmt_num(v));
  default_cell(fmt_num(def));
}

// Angles are radians inside and degrees in the file (`*_deg` fields), so the row shows degrees.
void row_angle(EditorState& ed, const char* path, double& rad, double def_rad) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  double deg = sim::rad_to_deg(rad);
  if (ui_input_double((std::string("##") + path).c_str(), &deg, "%g")) {
    rad = sim::deg_to_rad(deg);
    ed.touch();
  }
  track_item(path, WidgetKind::Input, fmt_num(deg));
  default_cell(fmt_num(sim::rad_to_deg(def_rad)));
}

void row_int(EditorState& ed, const char* path, int& v, int def) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  if (ui_input_int((std::string("##") + path).c_str(), &v)) ed.touch();
  track_item(path, WidgetKind::Input, std::to_string(v));
  default_cell(std::to_string(def));
}

void row_bool(EditorState& ed, const char* path, bool& v, bool def) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  if (ui_checkbox((std::string("##") + path).c_str(), &v)) ed.touch();
  track_item(path, WidgetKind::Checkbox, v ? "true" : "false", v);
  default_cell(def ? "true" : "false");
}

bool row_enum(EditorState& ed, const char* path, int& cur, int def, sim::EnumNames names) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  const bool changed = ui_combo((std::string("##") + path).c_str(), &cur, names.data(), int(names.size()), path);
  if (changed) ed.touch();
  default_cell(def >= 0 && size_t(def) < names.size() ? names[size_t(def)] : "?");
  return changed;
}

void row_u64(EditorState& ed, const char* path, uint64_t& v, uint64_t def) {
  unsigned long long seed = v;
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  if (ui_input_u64((std::string("##") + path).c_str(), &seed)) {
    v = seed;
    ed.touch();
  }
  track_item(path, WidgetKind::Input, std::to_string(seed));
  default_cell(std::to_string(def));
}

void row_text(EditorState& ed, const char* path, std::string& v, const std::string& def) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  if (ui_input_text((std::string("##") + path).c_str(), &v)) ed.touch();
  track_item(path, WidgetKind::Input, v);
  default_cell(def.empty() ? "\"\"" : def);
}

bool begin_param_table(const char* id) {
  if (!ImGui::BeginTable(id, 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp))
    return false;
  ImGui::TableSetupColumn("parameter", ImGuiTableColumnFlags_WidthStretch, 1.3f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 1.0f);
  ImGui::TableSetupColumn("default", ImGuiTableColumnFlags_WidthStretch, 0.6f);
  ImGui::TableHeadersRow();
  return true;
}

// One editor row per field of the table (sim/scenario/scenario_fields.h), labelled by its
// JSON path. Vec2 fields get one row per component ("center.x", "size.w");
// the optional spawn centre a "(custom)" checkbox and, when set, its two rows.
// Vertices are edited in the polygon table of the inspector instead.
template <class S>
void field_row(EditorState& ed, const std::string& prefix, const sim::Field<S>& f, S& s, const S& d) {
  const std::string path = prefix.empty() ? f.key : prefix + "." + f.key;
  std::visit(
      [&](auto m) {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, double S::*>) {
          if (f.degrees)
            row_angle(ed, path.c_str(), s.*m, d.*m);
          else
            row_double(ed, path.c_str(), s.*m, d.*m);
        } else if constexpr (std::is_same_v<M, int S::*>) {
          row_int(ed, path.c_str(), s.*m, d.*m);
        } else if constexpr (std::is_same_v<M, uint64_t S::*>) {
          row_u64(ed, path.c_str(), s.*m, d.*m);
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          row_bool(ed, path.c_str(), s.*m, d.*m);
        } else if constexpr (std::is_same_v<M, std::string S::*>) {
          row_text(ed, path.c_str(), s.*m, d.*m);
        } else if constexpr (std::is_same_v<M, sim::Vec2 S::*>) {
          row_double(ed, (path + "." + f.axes[0]).c_str(), (s.*m).x, (d.*m).x);
          row_double(ed, (path + "." + f.axes[1]).c_str(), (s.*m).y, (d.*m).y);
        } else if constexpr (std::is_same_v<M, sim::Vec2Component<S>>) {
          row_double(ed, path.c_str(), m.axis == 0 ? (s.*m.vec).x : (s.*m.vec).y,
                     m.axis == 0 ? (d.*m.vec).x : (d.*m.vec).y);
        } else if constexpr (std::is_same_v<M, std::optional<sim::Vec2> S::*>) {
          // Unset means the documented default (the team's side of the map, paper 4.3).
          auto& opt = s.*m;
          bool custom = opt.has_value();
          row_bool(ed, (path + " (custom)").c_str(), custom, false);
          if (custom != opt.has_value()) {
            if (custom) {
              const int team = static_cast<const void*>(&s) == static_cast<const void*>(&ed.scenario.blue) ? 1 : 0;
              opt = ed.scenario.spawn_center(team);
            } else {
              opt.reset();
            }
            ed.touch();
          }
          if (opt) {
            const int team = static_cast<const void*>(&s) == static_cast<const void*>(&ed.scenario.blue) ? 1 : 0;
            sim::Scenario side_default = ed.scenario;
            side_default.team(team).spawn_center.reset();
            const sim::Vec2 def = side_default.spawn_center(team);
            row_double(ed, (path + "." + f.axes[0]).c_str(), opt->x, def.x);
            row_double(ed, (path + "." + f.axes[1]).c_str(), opt->y, def.y);
          }
        } else if constexpr (std::is_same_v<M, std::vector<sim::Vec2> S::*>) {
          // The inspector's vertex table (draw_inspector_panel).
        } else {
          static_assert(std::is_same_v<M, sim::EnumMember<S>>);
          int cur = m.get(s);
          if (row_enum(ed, path.c_str(), cur, m.get(d), m.names)) m.set(s, cur);
        }
      },
      f.member);
}

// Optional fields (a checkbox that opens more rows) come after the plain ones.
template <class S>
void section_rows(EditorState& ed, const sim::Section<S>& sec, sim::Scenario& s, const sim::Scenario& d) {
  for (bool optional_pass : {false, true})
    for (const sim::Field<S>& f : *sec.fields)
      if (std::holds_alternative<std::optional<sim::Vec2> S::*>(f.member) == optional_pass)
        field_row(ed, sec.path, f, sec.get(s), sec.cget(d));
}

}  // namespace

void draw_islands_panel(EditorState& ed, const Layout& layout) {
  place_window(layout.left_top);
  ImGui::Begin("Islands", nullptr, kPanelFlags);
  if (ui_button("Add ellipse")) ed.add_island(sim::IslandShape::Ellipse);
  ImGui::SameLine();
  if (ui_button("Add rectangle")) ed.add_island(sim::IslandShape::Rectangle);
  ImGui::SameLine();
  if (ui_button("Add triangle")) ed.add_island(sim::IslandShape::Triangle);
  if (!ed.placing_polygon) {
    if (ui_button("Add polygon")) {
      ed.placing_polygon = true;
      ed.polygon_draft.clear();
      ed.set_info("click in the viewport to place polygon vertices");
    }
  } else {
    if (ui_button("Finish polygon")) ed.finish_polygon();
    ImGui::SameLine();
    if (ui_button("Cancel polygon")) ed.cancel_polygon();
    ImGui::SameLine();
    ImGui::Text("%d vertices", int(ed.polygon_draft.size()));
  }
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
  if (ui_button("Duplicate")) ed.duplicate_selected();
  ImGui::SameLine();
  if (ui_button("Delete")) ed.delete_selected();
  if (ui_button("Move up")) ed.move_selected(-1);
  ImGui::SameLine();
  if (ui_button("Move down")) ed.move_selected(+1);
  ImGui::Separator();
  ImGui::BeginChild("island list");
  for (size_t i = 0; i < ed.scenario.islands.size(); ++i) {
    const sim::Island& is = ed.scenario.islands[i];
    std::string label = std::to_string(i) + ": " + (is.name.empty() ? "(unnamed)" : is.name) + "  [" +
                        sim::kIslandShapeNames[int(is.shape)] + "]" + (is.objective ? "  objective" : "") +
                        (is.solid ? "  solid" : "");
    if (ui_selectable(label.c_str(), int(i) == ed.selected)) ed.selected = int(i);
    track_item(("island " + std::to_string(i)).c_str(), WidgetKind::Selectable);
  }
  if (ed.scenario.islands.empty()) ImGui::TextDisabled("no islands yet: add one above");
  ImGui::EndChild();
  ImGui::End();
}

void draw_inspector_panel(EditorState& ed, const Layout& layout) {
  place_window(layout.left_bottom);
  ImGui::Begin("Inspector", nullptr, kPanelFlags);
  if (ed.selected < 0 || ed.selected >= int(ed.scenario.islands.size())) {
    ImGui::TextDisabled("select an island in the list or the viewport");
    ImGui::End();
    return;
  }
  const size_t idx = size_t(ed.selected);
  sim::Island& is = ed.scenario.islands[idx];
  const sim::Island def;
  ImGui::Text("islands[%d]", ed.selected);
  if (begin_param_table("inspector")) {
    for (const sim::Field<sim::Island>& f : sim::island_fields()) {
      const bool polygon = is.shape == sim::IslandShape::Polygon;
      if ((f.applies == sim::Applies::Primitive && polygon) || (f.applies == sim::Applies::Polygon && !polygon))
        continue;
      if (std::string_view(f.key) != "shape") {
        field_row(ed, "", f, is, def);
        continue;
      }
      int shape = int(is.shape);
      if (row_enum(ed, "shape", shape, int(def.shape), sim::kIslandShapeNames) && shape != int(is.shape)) {
        // Turning a primitive into a polygon keeps its outline as editable vertices.
        if (shape == int(sim::IslandShape::Polygon) && is.vertices.empty()) {
          sim::Island flat = is;
          flat.quasi = 0.0;
          is.vertices = sim::island_outline(flat);
        }
        is.shape = sim::IslandShape(shape);
        if (is.shape != sim::IslandShape::Polygon) is.vertices.clear();
        ed.touch();
      }
    }
    ImGui::EndTable();
  }
  if (is.shape == sim::IslandShape::Polygon) {
    ImGui::Separator();
    ImGui::Text("vertices (%d, CCW; drag the handles in the viewport)", int(is.vertices.size()));
    int remove = -1;
    if (ImGui::BeginTable("vertices", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      for (size_t v = 0; v < is.vertices.size(); ++v) {
        ImGui::PushID(int(v));
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("[%d]", int(v));
        const std::string base = "vertices[" + std::to_string(v) + "]";
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-1);
        if (ui_input_double("##x", &is.vertices[v].x, "%g")) ed.touch();
        track_item((base + ".x").c_str(), WidgetKind::Input, fmt_num(is.vertices[v].x));
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-1);
        if (ui_input_double("##y", &is.vertices[v].y, "%g")) ed.touch();
        track_item((base + ".y").c_str(), WidgetKind::Input, fmt_num(is.vertices[v].y));
        ImGui::TableNextColumn();
        if (ui_button("x")) remove = int(v);
        track_item(("Remove " + base).c_str(), WidgetKind::Button);
        ImGui::PopID();
      }
      ImGui::EndTable();
    }
    if (remove >= 0) {
      is.vertices.erase(is.vertices.begin() + remove);
      refresh_polygon_bounds(is);
      ed.commit();
    }
    if (ui_button("Add vertex") && !is.vertices.empty()) {
      // Midpoint of the closing edge: keeps a simple polygon simple.
      is.vertices.push_back((is.vertices.back() + is.vertices.front()) * 0.5);
      refresh_polygon_bounds(is);
      ed.commit();
    }
  }
  ImGui::End();
}

void draw_scenario_panel(EditorState& ed, const Layout& layout) {
  place_window(layout.right);
  ImGui::Begin("Scenario", nullptr, kPanelFlags);
  sim::Scenario& s = ed.scenario;
  const sim::Scenario d;
  if (ImGui::BeginTabBar("scenario tabs")) {
    if (ui_tab("Teams")) {
      // Teams tab: the document, the map and both teams; Rules: everything else.
      sim::for_each_section([&](const auto& sec) {
        const std::string p = sec.path;
        if (p == "teams.red" || p == "teams.blue") {
          const bool red = p == "teams.red";
          ImGui::TextColored(red ? ImVec4(0.95f, 0.45f, 0.40f, 1.0f) : ImVec4(0.45f, 0.65f, 0.98f, 1.0f), "%s",
                             red ? "red team (left)" : "blue team (right)");
        }
        if (p.rfind("teams.", 0) == 0 && begin_param_table((p + "##teamtable").c_str())) {
          section_rows(ed, sec, s, d);
          ImGui::EndTable();
        }
        if (!p.empty()) return;
        // The document's own fields and the map, in the canonical key order.
        if (begin_param_table("general")) {
          for (const char* key : sim::document_keys()) {
            if (std::string_view(key) == "map") {
              for (const auto& f : sim::map_fields()) field_row(ed, "map", f, s, d);
              continue;
            }
            for (const auto& f : sim::document_fields())
              if (std::string_view(f.key) == key) field_row(ed, "", f, s, d);
          }
          ImGui::EndTable();
        }
      });
      ImGui::EndTabItem();
    }
    if (ui_tab("Rules")) {
      ImGui::BeginChild("rules scroll");
      if (begin_param_table("rules")) {
        sim::for_each_section([&](const auto& sec) {
          const std::string p = sec.path;
          if (!(p.empty() || p == "map" || p.rfind("teams.", 0) == 0)) section_rows(ed, sec, s, d);
        });
        ImGui::EndTable();
      }
      ImGui::EndChild();
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

void draw_problems_panel(EditorState& ed, const Layout& layout) {
  place_window(layout.bottom);
  ImGui::Begin("Problems", nullptr, kPanelFlags);
  if (ed.problems.empty()) {
    ui_text("Validation", "scenario is valid: no problems", kOkColour);
  } else {
    ui_text("Validation", std::to_string(ed.problems.size()) + " problem(s) - the scenario cannot be saved until fixed",
            kErrorColour);
    for (size_t i = 0; i < ed.problems.size(); ++i)
      ui_text(("Problem " + std::to_string(i)).c_str(), ed.problems[i].path + ": " + ed.problems[i].message,
              kErrorColour);
  }
  ImGui::End();
}

}  // namespace skyisle::app::ui
