// app/ui/editor_state.cpp — see editor_state.h.
#include "app/ui/editor_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/scenario/geometry.h"

namespace skyisle::app::ui {

EditorState::EditorState() { new_scenario(); }

void EditorState::new_scenario() {
  scenario = sim::Scenario{};
  path.clear();
  path_input.clear();
  selected = -1;
  placing_polygon = false;
  polygon_draft.clear();
  reset_history();
  saved_json_ = history_.front().json;
  dirty_ = false;
  set_info("new scenario");
}

void EditorState::reset_history() {
  history_.clear();
  history_.push_back({sim::scenario_to_json(scenario), scenario});
  index_ = 0;
  pending_ = false;
  problems = sim::validate_scenario(scenario);
}

bool EditorState::open(const std::string& file) {
  if (file.empty()) {
    set_error("open: type a scenario path in the Path field first");
    return false;
  }
  sim::ScenarioLoad load = sim::load_scenario_file(file);
  if (!load.scenario && !load.draft) {
    // Not a scenario at all (unreadable, not JSON): keep the current one and
    // list what is wrong in the Problems panel.
    std::string msg = "cannot open " + file;
    if (!load.problems.empty())
      msg += ": " + sim::format_problem(file, load.problems.front()) +
             (load.problems.size() > 1 ? " (+" + std::to_string(load.problems.size() - 1) + " more)" : "");
    set_error(msg);
    problems = load.problems;
    return false;
  }
  // A file with problems opens as far as it could be read, so it can be fixed
  // here; the Problems panel lists the file's problems until the next edit.
  scenario = load.scenario ? *load.scenario : *load.draft;
  path = file;
  path_input = file;
  selected = scenario.islands.empty() ? -1 : 0;
  placing_polygon = false;
  polygon_draft.clear();
  reset_history();
  saved_json_ = history_.front().json;
  dirty_ = false;
  if (load.scenario) {
    set_info("opened " + file);
  } else {
    problems = load.problems;
    set_error("opened " + file + " with " + std::to_string(problems.size()) +
              " problem(s), listed in the Problems panel: " + sim::format_problem(file, problems.front()));
  }
  return true;
}

bool EditorState::save(const std::string& file) {
  if (file.empty()) {
    set_error("save: type a file path in the Path field first");
    return false;
  }
  commit();
  problems = sim::validate_scenario(scenario);
  if (!problems.empty()) {
    set_error("not saved: " + std::to_string(problems.size()) + " problem(s), first " + problems.front().path +
              ": " + problems.front().message);
    return false;
  }
  std::string err;
  if (!sim::save_scenario_file(scenario, file, &err)) {
    set_error("not saved: " + err);
    return false;
  }
  path = file;
  path_input = file;
  saved_json_ = history_[index_].json;
  dirty_ = false;
  set_info("saved " + file);
  return true;
}

void EditorState::touch() {
  pending_ = true;
  problems = sim::validate_scenario(scenario);
}

void EditorState::commit() {
  pending_ = false;
  std::string json = sim::scenario_to_json(scenario);
  if (json != history_[index_].json) {
    history_.resize(index_ + 1);   // a new edit drops the redo branch
    history_.push_back({std::move(json), scenario});
    index_ = history_.size() - 1;
  }
  dirty_ = history_[index_].json != saved_json_;
  problems = sim::validate_scenario(scenario);
}

void EditorState::restore(size_t index) {
  index_ = index;
  scenario = history_[index].scenario;
  if (selected >= int(scenario.islands.size())) selected = int(scenario.islands.size()) - 1;
  dirty_ = history_[index].json != saved_json_;
  problems = sim::validate_scenario(scenario);
}

bool EditorState::undo() {
  commit();   // an edit still in flight becomes its own step first
  if (!can_undo()) {
    set_info("nothing to undo");
    return false;
  }
  restore(index_ - 1);
  set_info("undo");
  return true;
}

bool EditorState::redo() {
  if (!can_redo()) {
    set_info("nothing to redo");
    return false;
  }
  restore(index_ + 1);
  set_info("redo");
  return true;
}

namespace {

// Where a new island of `size` goes: the map centre when it is free, else the
// free spot nearest the centre on a grid over the map (bounding boxes apart,
// inside the map); the centre when the map is full.
sim::Vec2 free_spot(const sim::Scenario& s, sim::Vec2 size) {
  const sim::Vec2 mid = s.map_size * 0.5, half = size * 0.5;
  std::vector<sim::Aabb> taken;
  for (const sim::Island& is : s.islands) {
    const sim::Polygon outline = sim::island_outline(is);
    if (!outline.empty()) taken.push_back(sim::bounds(outline));
  }
  auto free_at = [&](sim::Vec2 c) {
    if (c.x - half.x < 0 || c.y - half.y < 0 || c.x + half.x > s.map_size.x || c.y + half.y > s.map_size.y)
      return false;
    for (const sim::Aabb& b : taken)
      if (c.x - half.x < b.hi.x && c.x + half.x > b.lo.x && c.y - half.y < b.hi.y && c.y + half.y > b.lo.y)
        return false;
    return true;
  };
  if (free_at(mid)) return mid;
  constexpr int kGrid = 16;
  sim::Vec2 best = mid;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kGrid; ++i)
    for (int j = 0; j <= kGrid; ++j) {
      const sim::Vec2 c{s.map_size.x * double(i) / kGrid, s.map_size.y * double(j) / kGrid};
      const double d = sim::length(c - mid);
      if (d < best_d && free_at(c)) best_d = d, best = c;
    }
  return best;
}

}  // namespace

void EditorState::add_island(sim::IslandShape shape) {
  sim::Island is;
  is.shape = shape;
  is.center = free_spot(scenario, is.size);
  // A new island is the objective while the scenario has none (in the paper
  // the objective is the island in the middle of the map).
  const bool has_objective = scenario.objective_index() >= 0;
  is.objective = !has_objective;
  is.name = std::string(sim::kIslandShapeNames[int(shape)]) + "-" + std::to_string(scenario.islands.size() + 1);
  if (shape == sim::IslandShape::Polygon) {
    // A square of the default size; edit it by dragging its vertex handles.
    const sim::Vec2 c = is.center, h = is.size * 0.5;
    is.vertices = {{c.x - h.x, c.y - h.y}, {c.x + h.x, c.y - h.y}, {c.x + h.x, c.y + h.y}, {c.x - h.x, c.y + h.y}};
  }
  scenario.islands.push_back(std::move(is));
  selected = int(scenario.islands.size()) - 1;
  commit();
  set_info("added " + scenario.islands.back().name);
}

void EditorState::duplicate_selected() {
  if (selected < 0 || selected >= int(scenario.islands.size())) return set_error("duplicate: select an island first");
  sim::Island copy = scenario.islands[size_t(selected)];
  copy.objective = false;   // one capture zone per scenario
  const sim::Vec2 offset{20.0, -20.0};
  copy.center = copy.center + offset;
  for (sim::Vec2& v : copy.vertices) v = v + offset;
  copy.name += "-copy";
  scenario.islands.insert(scenario.islands.begin() + selected + 1, std::move(copy));
  ++selected;
  commit();
  set_info("duplicated island");
}

void EditorState::delete_selected() {
  if (selected < 0 || selected >= int(scenario.islands.size())) return set_error("delete: select an island first");
  scenario.islands.erase(scenario.islands.begin() + selected);
  selected = std::min(selected, int(scenario.islands.size()) - 1);
  commit();
  set_info("deleted island");
}

void EditorState::move_selected(int delta) {
  const int to = selected + delta;
  if (selected < 0 || to < 0 || to >= int(scenario.islands.size())) return;
  std::swap(scenario.islands[size_t(selected)], scenario.islands[size_t(to)]);
  selected = to;
  commit();
}

bool EditorState::finish_polygon() {
  sim::Polygon p = polygon_draft;
  // Clicks may go either way round; islands are stored CCW (docs/scenario-reference.md, `islands`).
  if (p.size() >= 3 && sim::signed_area(p) < 0) std::reverse(p.begin(), p.end());
  const std::string why = p.size() < 3 ? "a polygon needs at least 3 vertices" : sim::polygon_problem(p);
  if (!why.empty()) {
    set_error("polygon not added: " + why);
    return false;
  }
  sim::Island is;
  is.shape = sim::IslandShape::Polygon;
  is.vertices = std::move(p);
  is.objective = scenario.objective_index() < 0;
  is.name = "polygon-" + std::to_string(scenario.islands.size() + 1);
  refresh_polygon_bounds(is);
  scenario.islands.push_back(std::move(is));
  selected = int(scenario.islands.size()) - 1;
  placing_polygon = false;
  polygon_draft.clear();
  commit();
  set_info("added " + scenario.islands.back().name);
  return true;
}

void EditorState::cancel_polygon() {
  placing_polygon = false;
  polygon_draft.clear();
}

void EditorState::set_error(const std::string& msg) {
  status = msg;
  status_is_error = true;
}

void EditorState::set_info(const std::string& msg) {
  status = msg;
  status_is_error = false;
}

void refresh_polygon_bounds(sim::Island& island) {
  if (island.vertices.empty()) return;
  const sim::Aabb b = sim::bounds(island.vertices);
  island.center = (b.lo + b.hi) * 0.5;
  island.size = b.hi - b.lo;
}

}  // namespace skyisle::app::ui
