// app/ui/ui_app.h — the whole interface: a toolbar with the three modes (scenario
// editor, replay viewer, training dashboard) over their panels. UiApp::draw is a
// function of the application state (EditorState, ReplayViewer, Dashboard) plus
// ImGui's own input state; HeadlessUi runs it off-screen on an OSMesa context.
#pragma once
#include <memory>
#include <string>

#include "app/ui/dashboard.h"
#include "app/ui/editor_state.h"
#include "app/ui/imgui_backend.h"
#include "app/ui/replay_viewer.h"
#include "app/ui/viewport.h"
#include "app/ui/widget_registry.h"
#include "render/image.h"
#include "render/osmesa_context.h"

namespace skyisle::app::ui {

enum class Mode : uint8_t { Editor, Replay, Dashboard };

class UiApp {
 public:
  EditorState editor;
  ReplayViewer replay;
  Dashboard dashboard;
  WidgetRegistry registry;

  Mode mode() const { return mode_; }
  void request_mode(Mode m) { mode_ = m; mode_request_ = true; }
  // One frame of widgets (between ImGui::NewFrame and ImGui::Render).
  void draw();

 private:
  Mode mode_ = Mode::Editor;
  bool mode_request_ = true;
  ViewportDrag drag_;
  enum class Pending : uint8_t { None, New, Open } pending_ = Pending::None;
  void draw_toolbar(const Layout& layout);
  void draw_unsaved_guard();
  void editor_shortcuts();
  void request(Pending p);
};

// The interface on an OSMesa context, frame by frame: feed input through io(),
// call frame(), read the pixels with capture().
class HeadlessUi {
 public:
  HeadlessUi(int width, int height);
  ~HeadlessUi();
  UiApp& app() { return app_; }
  ImGuiIO& io() { return session_->io(); }
  int width() const { return width_; }
  int height() const { return height_; }
  // NewFrame, UiApp::draw, Render into the context's buffer.
  void frame();
  long frames() const { return frames_; }
  // The last rendered frame.
  void capture(render::Image& out);
  ImGuiStyle& style();

 private:
  int width_, height_;
  long frames_ = 0;
  std::unique_ptr<render::OsmesaContext> ctx_;
  std::unique_ptr<ImGuiSession> session_;
  UiApp app_;
};

}  // namespace skyisle::app::ui
