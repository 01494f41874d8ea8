// app/ui/ui_app.cpp — see ui_app.h.
#include "app/ui/ui_app.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>

#include <cstring>

#include "app/ui/editor_panels.h"

namespace skyisle::app::ui {
namespace {
const ImVec4 kErrorColour(1.0f, 0.42f, 0.38f, 1.0f);
const ImVec4 kInfoColour(0.70f, 0.76f, 0.82f, 1.0f);
}  // namespace

void UiApp::request(Pending p) {
  // The unsaved-changes guard: New/Open over a dirty scenario asks first.
  if (editor.dirty()) {
    pending_ = p;
    ImGui::OpenPopup("Unsaved changes");
    return;
  }
  if (p == Pending::New) editor.new_scenario();
  if (p == Pending::Open) editor.open(editor.path_input);
}

void UiApp::draw_unsaved_guard() {
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.4f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove)) {
    ImGui::Text("The scenario has unsaved changes%s.", editor.path.empty() ? "" : (" to " + editor.path).c_str());
    ImGui::TextUnformatted(pending_ == Pending::New ? "Discard them and start a new scenario?"
                                                    : "Discard them and open the file?");
    if (ui_button("Discard changes")) {
      if (pending_ == Pending::New) editor.new_scenario();
      if (pending_ == Pending::Open) editor.open(editor.path_input);
      pending_ = Pending::None;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ui_button("Cancel")) {
      pending_ = Pending::None;
      editor.set_info("kept the unsaved scenario");
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void UiApp::editor_shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  // Text fields keep their own Ctrl+Z; scenario undo applies elsewhere.
  if (io.WantTextInput || !io.KeyCtrl) return;
  if (ImGui::IsKeyPressed('Z', false)) {
    if (io.KeyShift) editor.redo();
    else editor.undo();
  } else if (ImGui::IsKeyPressed('Y', false)) {
    editor.redo();
  } else if (ImGui::IsKeyPressed('S', false)) {
    editor.save(editor.path.empty() ? editor.path_input : editor.path);
  }
}

void UiApp::draw_toolbar(const Layout& layout) {
  place_window(layout.toolbar);
  ImGui::Begin("Toolbar", nullptr, kPanelFlags | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  if (ImGui::BeginTabBar("modes")) {
    const struct { const char* label; Mode m; } tabs[] = {
        {"Scenario editor", Mode::Editor}, {"Replay viewer", Mode::Replay}, {"Training dashboard", Mode::Dashboard}};
    for (const auto& t : tabs) {
      const ImGuiTabItemFlags f = (mode_request_ && mode_ == t.m) ? ImGuiTabItemFlags_SetSelected : 0;
      const bool open = ImGui::BeginTabItem(t.label, nullptr, f);
      track_item(t.label, WidgetKind::Tab);
      if (open) {
        if (!mode_request_) mode_ = t.m;
        ImGui::EndTabItem();
      }
    }
    mode_request_ = false;
    ImGui::EndTabBar();
  }
  if (mode_ == Mode::Editor) {
    if (ui_button("New")) request(Pending::New);
    ImGui::SameLine();
    if (ui_button("Open")) request(Pending::Open);
    ImGui::SameLine();
    if (ui_button("Save")) editor.save(editor.path.empty() ? editor.path_input : editor.path);
    ImGui::SameLine();
    if (ui_button("Save as")) editor.save(editor.path_input);
    ImGui::SameLine();
    ImGui::BeginDisabled(!editor.can_undo());
    if (ui_button("Undo")) editor.undo();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!editor.can_redo());
    if (ui_button("Redo")) editor.redo();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::TextUnformatted("Path");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(420);
    ui_input_text("##path", &editor.path_input);
    track_item("Path", WidgetKind::Input, editor.path_input);
    ImGui::SameLine();
    ImGui::Text("%s%s", editor.path.empty() ? "untitled" : editor.path.c_str(), editor.dirty() ? " *" : "");
    ImGui::SameLine();
    ui_text("Status", editor.status, editor.status_is_error ? kErrorColour : kInfoColour);
    draw_unsaved_guard();
  } else if (mode_ == Mode::Replay) {
    ImGui::TextUnformatted(replay.loaded() ? "replay loaded" : "no replay open");
  } else {
    ImGui::Text("%d run(s) overlaid", int(dashboard.runs().size()));
  }
  ImGui::End();
}

void UiApp::draw() {
  ImGui::GetIO().UserData = &registry;
  registry.begin_frame();
  const Layout layout = Layout::compute(ImGui::GetIO().DisplaySize);
  draw_toolbar(layout);
  switch (mode_) {
    case Mode::Editor:
      editor_shortcuts();
      draw_islands_panel(editor, layout);
      draw_inspector_panel(editor, layout);
      draw_editor_viewport(editor, drag_, layout);
      draw_scenario_panel(editor, layout);
      draw_problems_panel(editor, layout);
      editor.end_frame(ImGui::IsAnyItemActive() || drag_.kind != ViewportDrag::Kind::None);
      break;
    case Mode::Replay: replay.draw(layout); break;
    case Mode::Dashboard: dashboard.draw(layout); break;
  }
  registry.end_frame();
}

HeadlessUi::HeadlessUi(int width, int height) : width_(width), height_(height) {
  ctx_ = std::make_unique<render::OsmesaContext>(width, height);
  ctx_->make_current();
  session_ = std::make_unique<ImGuiSession>(width, height);
}

HeadlessUi::~HeadlessUi() {
  ctx_->make_current();
  session_.reset();
}

void HeadlessUi::frame() {
  ctx_->make_current();   // an export may have bound render/'s own context
  session_->new_frame();
  app_.draw();
  session_->render();
  // OSMesa queues GL commands until a flush: without one, a long session grows
  // the driver's command buffer frame after frame.
  glFinish();
  ++frames_;
}

void HeadlessUi::capture(render::Image& out) {
  ctx_->make_current();
  glFinish();
  out.width = width_;
  out.height = height_;
  out.rgba.resize(size_t(width_) * size_t(height_) * 4);
  std::memcpy(out.rgba.data(), ctx_->pixels(), out.rgba.size());
  for (size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 255;   // frames are opaque
}

ImGuiStyle& HeadlessUi::style() {
  (void)session_->io();
  return ImGui::GetStyle();
}

}  // namespace skyisle::app::ui
