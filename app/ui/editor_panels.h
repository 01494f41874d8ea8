// app/ui/editor_panels.h — the scenario editor's panels: islands list,
// inspector, teams, rules (every parameter of docs/scenario-reference.md with
// its default shown) and the live validation messages with their JSON paths.
#pragma once
#include "app/ui/editor_state.h"
#include "app/ui/layout.h"

namespace skyisle::app::ui {

void draw_islands_panel(EditorState& ed, const Layout& layout);
void draw_inspector_panel(EditorState& ed, const Layout& layout);
void draw_scenario_panel(EditorState& ed, const Layout& layout);   // Teams / Rules tabs
void draw_problems_panel(EditorState& ed, const Layout& layout);

}  // namespace skyisle::app::ui
