// app/ui/widget_registry.cpp — see widget_registry.h.
#include "app/ui/widget_registry.h"

#include <imgui_internal.h>
#include <imgui_stdlib.h>

#include <cinttypes>
#include <cstdio>

namespace skyisle::app::ui {
namespace {

std::string visible_part(const std::string& label) {
  const size_t p = label.find("##");
  return p == std::string::npos ? label : label.substr(0, p);
}

}  // namespace

const WidgetRecord* WidgetRegistry::find(const std::string& query, std::string* why) const {
  std::string window, label = query;
  // "Window/label" only when the prefix names a window seen this frame.
  if (const size_t slash = query.find('/'); slash != std::string::npos) {
    const std::string w = query.substr(0, slash);
    for (const WidgetRecord& r : last_)
      if (r.window == w) { window = w; label = query.substr(slash + 1); break; }
  }
  for (int pass = 0; pass < 2; ++pass) {
    const WidgetRecord* hit = nullptr;
    int count = 0;
    for (const WidgetRecord& r : last_) {
      if (!window.empty() && r.window != window) continue;
      const bool match = pass == 0 ? r.label == label : visible_part(r.label) == label;
      if (match) { if (!hit) hit = &r; ++count; }
    }
    if (count == 1) return hit;
    if (count > 1) {
      if (why) *why = "widget \"" + query + "\" is ambiguous (" + std::to_string(count) +
                      " matches; prefix it with its window, e.g. \"" + hit->window + "/" + label + "\")";
      return nullptr;
    }
  }
  if (why) *why = "no widget labelled \"" + query + "\" on screen";
  return nullptr;
}

bool WidgetRegistry::any_text_contains(const std::string& needle) const {
  for (const WidgetRecord& r : last_)
    if (r.kind == WidgetKind::Text && r.text.find(needle) != std::string::npos) return true;
  return false;
}

WidgetRegistry* current_registry() {
  if (!ImGui::GetCurrentContext()) return nullptr;
  return static_cast<WidgetRegistry*>(ImGui::GetIO().UserData);
}

void track_item(const char* label, WidgetKind kind, const std::string& text, bool checked) {
  WidgetRegistry* reg = current_registry();
  if (!reg) return;
  ImGuiWindow* win = ImGui::GetCurrentWindow();
  WidgetRecord r;
  r.label = label;
  r.window = win ? win->Name : "";
  // Child windows are named "Parent/Child_xxx": address by the top window.
  if (const size_t s = r.window.find('/'); s != std::string::npos) r.window.resize(s);
  r.min = ImGui::GetItemRectMin();
  r.max = ImGui::GetItemRectMax();
  r.kind = kind;
  r.visible = ImGui::IsItemVisible();
  r.checked = checked;
  r.text = text;
  reg->add(std::move(r));
}

bool ui_button(const char* label, ImVec2 size) {
  const bool pressed = ImGui::Button(label, size);
  track_item(label, WidgetKind::Button);
  return pressed;
}

bool ui_checkbox(const char* label, bool* v) {
  const bool changed = ImGui::Checkbox(label, v);
  track_item(label, WidgetKind::Checkbox, *v ? "true" : "false", *v);
  return changed;
}

bool ui_input_double(const char* label, double* v, const char* fmt) {
  const bool changed = ImGui::InputDouble(label, v, 0.0, 0.0, fmt);
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, *v);
  track_item(label, WidgetKind::Input, buf);
  return changed;
}

bool ui_input_int(const char* label, int* v) {
  const bool changed = ImGui::InputInt(label, v, 0, 0);
  track_item(label, WidgetKind::Input, std::to_string(*v));
  return changed;
}

bool ui_input_u64(const char* label, unsigned long long* v) {
  const bool changed = ImGui::InputScalar(label, ImGuiDataType_U64, v);
  track_item(label, WidgetKind::Input, std::to_string(*v));
  return changed;
}

bool ui_input_text(const char* label, std::string* s) {
  const bool changed = ImGui::InputText(label, s);
  track_item(label, WidgetKind::Input, *s);
  return changed;
}

bool ui_path_field(const char* caption, const char* id, const char* item, std::string* path) {
  ImGui::TextUnformatted(caption);
  ImGui::SetNextItemWidth(-1);
  const bool changed = ui_input_text(id, path);
  track_item(item, WidgetKind::Input, *path);
  return changed;
}

bool ui_combo(const char* label, int* current, const char* const items[], int n, const char* name) {
  if (!name) name = label;
  bool changed = false;
  const char* preview = (*current >= 0 && *current < n) ? items[*current] : "";
  const bool open = ImGui::BeginCombo(label, preview);
  track_item(name, WidgetKind::Combo, preview);
  if (open) {
    const std::string base = std::string(name) + "/";
    for (int i = 0; i < n; ++i) {
      ImGui::PushID(i);
      if (ImGui::Selectable(items[i], i == *current)) {
        *current = i;
        changed = true;
      }
      track_item((base + items[i]).c_str(), WidgetKind::ComboItem);
      ImGui::PopID();
    }
    ImGui::EndCombo();
  }
  return changed;
}

bool ui_selectable(const char* label, bool selected) {
  const bool clicked = ImGui::Selectable(label, selected);
  track_item(label, WidgetKind::Selectable);
  return clicked;
}

bool ui_tab(const char* label) {
  const bool open = ImGui::BeginTabItem(label);
  track_item(label, WidgetKind::Tab);
  return open;
}

void ui_text(const char* id, const std::string& text, ImVec4 colour) {
  if (colour.w > 0)
    ImGui::TextColored(colour, "%s", text.c_str());
  else
    ImGui::TextUnformatted(text.c_str());
  track_item(id, WidgetKind::Text, text);
}

bool edit_committed() { return ImGui::IsItemDeactivatedAfterEdit(); }

}  // namespace skyisle::app::ui
