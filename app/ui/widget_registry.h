// app/ui/widget_registry.h — the item rects of the last frame, by label, so a UI
// script can address widgets by what they say rather than by pixel coordinates.
// Widgets are drawn through the thin wrappers below, which call the ImGui widget
// and record its rect. The registry of the current ImGui context is reached via
// io.UserData (set by UiApp), so there is no global state.
#pragma once
#include <imgui.h>

#include <string>
#include <vector>

namespace skyisle::app::ui {

enum class WidgetKind : uint8_t { Button, Checkbox, Input, Combo, ComboItem, Selectable, Tab, Text, Canvas };

struct WidgetRecord {
  std::string label;      // as passed to ImGui, "##" suffix included
  std::string window;     // name of the window it lives in
  ImVec2 min, max;        // screen rect
  WidgetKind kind = WidgetKind::Text;
  bool visible = true;    // inside its window's clip rect
  bool checked = false;   // checkboxes: current value
  std::string text;       // inputs: current value as text; Text: the string shown
};

class WidgetRegistry {
 public:
  void begin_frame() { building_.clear(); }
  void end_frame() { last_.swap(building_); }
  void add(WidgetRecord r) { building_.push_back(std::move(r)); }
  const std::vector<WidgetRecord>& last_frame() const { return last_; }
  // Exact label, else the visible part before "##"; "Window/label" narrows the
  // window. Returns nullptr and sets *why (not found / ambiguous) on failure.
  const WidgetRecord* find(const std::string& label, std::string* why) const;
  // True when any recorded Text widget contains `needle`.
  bool any_text_contains(const std::string& needle) const;

 private:
  std::vector<WidgetRecord> last_, building_;
};

// The registry of the current ImGui context (nullptr when none is attached).
WidgetRegistry* current_registry();
// Records the last item ImGui submitted under `label`.
void track_item(const char* label, WidgetKind kind, const std::string& text = {}, bool checked = false);

// Widget wrappers: same meaning as the ImGui call they name, plus tracking.
bool ui_button(const char* label, ImVec2 size = ImVec2(0, 0));
bool ui_checkbox(const char* label, bool* v);
bool ui_input_double(const char* label, double* v, const char* fmt = "%.3f");
bool ui_input_int(const char* label, int* v);
bool ui_input_u64(const char* label, unsigned long long* v);
bool ui_input_text(const char* label, std::string* s);
// A caption line, then a full-width text input (ImGui id `id`) tracked as
// `item` — the file or folder field at the top of the viewer and dashboard.
bool ui_path_field(const char* caption, const char* id, const char* item, std::string* path);
// A combo over `n` items, tracked as `name` (default: the label); each item is
// tracked as "NAME/ITEM" while the combo is open.
bool ui_combo(const char* label, int* current, const char* const items[], int n, const char* name = nullptr);
bool ui_selectable(const char* label, bool selected);
bool ui_tab(const char* label);   // BeginTabItem; caller calls EndTabItem when true
// A line of text, tracked under `id` so scripts/tests can read it.
void ui_text(const char* id, const std::string& text, ImVec4 colour = ImVec4(0, 0, 0, 0));

// The edit that just finished (item deactivated after an edit): the moment an
// undo snapshot is taken, so one typed number is one undo step.
bool edit_committed();

}  // namespace skyisle::app::ui
