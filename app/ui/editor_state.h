// app/ui/editor_state.h — the application state of the scenario editor. The UI
// is a pure function of it (immediate mode, one source of truth): panels edit
// `scenario` in place and no widget keeps a mirror that could drift from it.
// Undo/redo keeps canonical JSON snapshots (sim::scenario_to_json) next to the
// Scenario they came from, so an undo restores the exact bytes that were saved,
// valid or not.
#pragma once
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace skyisle::app::ui {

class EditorState {
 public:
  EditorState();

  sim::Scenario scenario;
  std::string path;                 // file being edited ("" = untitled)
  std::string path_input;           // the Path field of the toolbar
  int selected = -1;                // selected island, -1 none
  std::vector<sim::Problem> problems;  // live validate_scenario result
  std::string status;               // last message shown in the toolbar
  bool status_is_error = false;

  // Polygon being placed by clicks in the viewport (Add polygon tool).
  bool placing_polygon = false;
  std::vector<sim::Vec2> polygon_draft;

  void new_scenario();
  // Loads `file`; on failure the current scenario stays and the error is shown.
  bool open(const std::string& file);
  // Refuses (error shown, disk untouched) while validation problems exist.
  bool save(const std::string& file);

  // The scenario changed (live, e.g. while a value is typed): revalidate, and
  // take the undo snapshot once no widget is active any more (end_frame).
  void touch();
  void end_frame(bool input_active) {
    if (pending_ && !input_active) commit();
  }
  // Takes an undo snapshot when the scenario differs from the last one.
  void commit();
  bool can_undo() const { return index_ > 0; }
  bool can_redo() const { return index_ + 1 < history_.size(); }
  bool undo();
  bool redo();
  bool dirty() const { return dirty_; }
  size_t history_size() const { return history_.size(); }

  // Island list operations (each one undo step).
  void add_island(sim::IslandShape shape);
  void duplicate_selected();
  void delete_selected();
  void move_selected(int delta);    // reorder: -1 up, +1 down
  // Adds the draft as a polygon island when it is usable; else an error is shown
  // and the draft is kept for correction.
  bool finish_polygon();
  void cancel_polygon();

  void set_error(const std::string& msg);
  void set_info(const std::string& msg);

 private:
  struct Snapshot {
    std::string json;
    sim::Scenario scenario;
  };
  std::vector<Snapshot> history_;
  size_t index_ = 0;
  std::string saved_json_;          // canonical JSON at the last open/save/new
  bool dirty_ = false;
  bool pending_ = false;
  void reset_history();
  void restore(size_t index);
};

// Bounding box of a polygon island's vertices (its center/size fields).
void refresh_polygon_bounds(sim::Island& island);

}  // namespace skyisle::app::ui
