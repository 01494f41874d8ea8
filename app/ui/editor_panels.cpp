// app/ui/editor_panels.cpp — see editor_panels.h. Every widget edits the scenario
// in place (no mirrors); EditorState::touch revalidates live and the undo
// snapshot is taken when the edit finishes.
#include "app/ui/editor_panels.h"

#include <cstdio>
#include <string>

#include "app/ui/widget_registry.h"
#include "sim/geometry.h"

namespace skyisle::app::ui {
namespace {

const ImVec4 kErrorColour(1.0f, 0.42f, 0.38f, 1.0f);
const ImVec4 kOkColour(0.55f, 0.85f, 0.45f, 1.0f);
const ImVec4 kDefaultColour(0.55f, 0.58f, 0.62f, 1.0f);

const char* const kShapeNames[] = {"ellipse", "rectangle", "triangle", "polygon"};
const char* const kFormationNames[] = {"wedge", "line", "circle"};
const char* const kProfileNames[] = {"default", "table1"};
const char* const kAllocationNames[] = {"individual", "team", "dynamic"};

// One row of a parameter table: name, value widget, default (issue 5: "every
// parameter with its default shown"). The widget label is the JSON path.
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

// Angles are radians inside and degrees in the file (SPEC 2), so the row shows degrees.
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

template <typename E>
void row_enum(EditorState& ed, const char* path, E& v, E def, const char* const names[], int n) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(path);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  int cur = int(v);
  if (ui_combo((std::string("##") + path).c_str(), &cur, names, n, path)) {
    v = E(cur);
    ed.touch();
  }
  default_cell(names[int(def)]);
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

void uav_rows(EditorState& ed, const std::string& p, sim::UavTypeParams& u, const sim::UavTypeParams& d) {
  row_double(ed, (p + ".max_speed").c_str(), u.max_speed, d.max_speed);
  row_double(ed, (p + ".min_speed").c_str(), u.min_speed, d.min_speed);
  row_double(ed, (p + ".hit_points").c_str(), u.hit_points, d.hit_points);
  row_angle(ed, (p + ".max_turn_deg").c_str(), u.max_turn, d.max_turn);
  row_double(ed, (p + ".radar_range").c_str(), u.radar_range, d.radar_range);
}

void team_block(EditorState& ed, const char* name, sim::TeamParams& t, const sim::TeamParams& d, int team) {
  const std::string p = name;
  if (!begin_param_table((p + "##teamtable").c_str())) return;
  row_int(ed, (p + ".size").c_str(), t.size, d.size);
  row_int(ed, (p + ".recon").c_str(), t.recon, d.recon);
  row_enum(ed, (p + ".formation").c_str(), t.formation, d.formation, kFormationNames, 3);
  row_double(ed, (p + ".spawn_radius").c_str(), t.spawn_radius, d.spawn_radius);
  row_double(ed, (p + ".spacing").c_str(), t.spacing, d.spacing);
  row_text(ed, (p + ".policy").c_str(), t.policy, d.policy);
  // Spawn centre: optional; unset means the default side of the map (paper 4.3).
  bool custom = t.spawn_center.has_value();
  row_bool(ed, (p + ".spawn_center (custom)").c_str(), custom, false);
  if (custom != t.spawn_center.has_value()) {
    if (custom) t.spawn_center = ed.scenario.spawn_center(team);
    else t.spawn_center.reset();
    ed.touch();
  }
  if (t.spawn_center) {
    const sim::Vec2 def = [&] {
      sim::Scenario tmp = ed.scenario;
      tmp.team(team).spawn_center.reset();
      return tmp.spawn_center(team);
    }();
    row_double(ed, (p + ".spawn_center.x").c_str(), t.spawn_center->x, def.x);
    row_double(ed, (p + ".spawn_center.y").c_str(), t.spawn_center->y, def.y);
  }
  ImGui::EndTable();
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
                        kShapeNames[int(is.shape)] + "]" + (is.objective ? "  objective" : "") +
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
    row_text(ed, "name", is.name, def.name);
    int shape = int(is.shape);
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted("shape");
    ImGui::TableNextColumn();
    ImGui::SetNextItemWidth(-1);
    if (ui_combo("##shape", &shape, kShapeNames, 4, "shape") && shape != int(is.shape)) {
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
    default_cell(kShapeNames[int(def.shape)]);
    if (is.shape != sim::IslandShape::Polygon) {
      row_double(ed, "center.x", is.center.x, def.center.x);
      row_double(ed, "center.y", is.center.y, def.center.y);
      row_double(ed, "size.w", is.size.x, def.size.x);
      row_double(ed, "size.h", is.size.y, def.size.y);
      row_angle(ed, "rotation_deg", is.rotation, def.rotation);
    }
    row_double(ed, "quasi", is.quasi, def.quasi);
    unsigned long long seed = is.quasi_seed;
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted("quasi_seed");
    ImGui::TableNextColumn();
    ImGui::SetNextItemWidth(-1);
    if (ui_input_u64("##quasi_seed", &seed)) {
      is.quasi_seed = seed;
      ed.touch();
    }
    track_item("quasi_seed", WidgetKind::Input, std::to_string(seed));
    default_cell(std::to_string(def.quasi_seed));
    row_bool(ed, "objective", is.objective, def.objective);
    row_bool(ed, "solid", is.solid, def.solid);
    row_bool(ed, "blocks_sight", is.blocks_sight, def.blocks_sight);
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
      if (begin_param_table("general")) {
        row_text(ed, "name", s.name, d.name);
        row_text(ed, "description", s.description, d.description);
        row_double(ed, "map.width", s.map_size.x, d.map_size.x);
        row_double(ed, "map.height", s.map_size.y, d.map_size.y);
        row_int(ed, "max_steps", s.max_steps, d.max_steps);
        ImGui::EndTable();
      }
      ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.40f, 1.0f), "red team (left)");
      team_block(ed, "teams.red", s.red, d.red, 0);
      ImGui::TextColored(ImVec4(0.45f, 0.65f, 0.98f, 1.0f), "blue team (right)");
      team_block(ed, "teams.blue", s.blue, d.blue, 1);
      ImGui::EndTabItem();
    }
    if (ui_tab("Rules")) {
      ImGui::BeginChild("rules scroll");
      if (begin_param_table("rules")) {
        uav_rows(ed, "uav.fighter", s.fighter, d.fighter);
        uav_rows(ed, "uav.recon", s.recon, d.recon);
        row_angle(ed, "flight.max_roll_deg", s.flight.max_roll, d.flight.max_roll);
        row_angle(ed, "flight.max_roll_rate_deg", s.flight.max_roll_rate, d.flight.max_roll_rate);
        row_double(ed, "flight.max_accel", s.flight.max_accel, d.flight.max_accel);
        row_double(ed, "combat.damage", s.combat.damage, d.combat.damage);
        row_double(ed, "combat.weapon_range", s.combat.weapon_range, d.combat.weapon_range);
        row_angle(ed, "combat.attack_cone_deg", s.combat.attack_cone, d.combat.attack_cone);
        row_double(ed, "combat.hit_probability", s.combat.hit_probability, d.combat.hit_probability);
        row_double(ed, "combat.aim_bias", s.combat.aim_bias, d.combat.aim_bias);
        row_int(ed, "combat.missiles", s.combat.missiles, d.combat.missiles);
        row_int(ed, "combat.cooldown_steps", s.combat.cooldown_steps, d.combat.cooldown_steps);
        row_int(ed, "combat.missile_delay_steps", s.combat.missile_delay_steps, d.combat.missile_delay_steps);
        row_bool(ed, "combat.uav_collisions", s.combat.uav_collisions, d.combat.uav_collisions);
        row_bool(ed, "ew.enabled", s.ew.enabled, d.ew.enabled);
        row_int(ed, "ew.frequencies", s.ew.frequencies, d.ew.frequencies);
        row_double(ed, "ew.jam_range", s.ew.jam_range, d.ew.jam_range);
        row_angle(ed, "ew.jam_sector_deg", s.ew.jam_sector, d.ew.jam_sector);
        row_double(ed, "ew.spot_factor", s.ew.spot_factor, d.ew.spot_factor);
        row_double(ed, "ew.barrage_factor", s.ew.barrage_factor, d.ew.barrage_factor);
        row_double(ed, "ew.passive_range", s.ew.passive_range, d.ew.passive_range);
        row_int(ed, "ew.hop_period", s.ew.hop_period, d.ew.hop_period);
        row_bool(ed, "sensing.line_of_sight", s.sensing.line_of_sight, d.sensing.line_of_sight);
        row_angle(ed, "sensing.fighter_radar_cone_deg", s.sensing.fighter_radar_cone, d.sensing.fighter_radar_cone);
        row_double(ed, "sensing.position_noise", s.sensing.position_noise, d.sensing.position_noise);
        row_angle(ed, "sensing.bearing_noise_deg", s.sensing.bearing_noise, d.sensing.bearing_noise);
        row_int(ed, "sensing.comm_delay_steps", s.sensing.comm_delay_steps, d.sensing.comm_delay_steps);
        row_int(ed, "capture.capture_steps", s.capture.capture_steps, d.capture.capture_steps);
        row_int(ed, "capture.decay_steps", s.capture.decay_steps, d.capture.decay_steps);
        row_enum(ed, "rewards.profile", s.rewards.profile, d.rewards.profile, kProfileNames, 2);
        row_enum(ed, "rewards.allocation", s.rewards.allocation, d.rewards.allocation, kAllocationNames, 3);
        row_double(ed, "rewards.kill", s.rewards.kill, d.rewards.kill);
        row_double(ed, "rewards.failed_attack", s.rewards.failed_attack, d.rewards.failed_attack);
        row_double(ed, "rewards.detect", s.rewards.detect, d.rewards.detect);
        row_double(ed, "rewards.destroyed", s.rewards.destroyed, d.rewards.destroyed);
        row_double(ed, "rewards.survive", s.rewards.survive, d.rewards.survive);
        row_double(ed, "rewards.capture", s.rewards.capture, d.rewards.capture);
        row_double(ed, "rewards.assist", s.rewards.assist, d.rewards.assist);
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
    ui_text("Validation", std::to_string(ed.problems.size()) + " problem(s) — the scenario cannot be saved until fixed",
            kErrorColour);
    for (size_t i = 0; i < ed.problems.size(); ++i)
      ui_text(("Problem " + std::to_string(i)).c_str(), ed.problems[i].path + ": " + ed.problems[i].message,
              kErrorColour);
  }
  ImGui::End();
}

}  // namespace skyisle::app::ui
