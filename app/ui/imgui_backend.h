// app/ui/imgui_backend.h — one Dear ImGui context drawn with the OpenGL3 backend
// into whatever GL context is current (OSMesa here). Headless reproducibility
// (the same script gives the same pixels on every run): fixed DisplaySize and
// DeltaTime = 1/60, no ini file, the embedded ProggyClean font, no clock reads.
// Input is fed by the caller (a UI script or the GLFW window) through the io
// struct before new_frame().
#pragma once
#include <imgui.h>

namespace skyisle::app::ui {

// Indices into io.KeysDown[]: 'A'..'Z' are ASCII (as GLFW's key codes), the named
// keys of ImGuiKey_ sit at kNamedKeyBase + ImGuiKey_xxx.
constexpr int kNamedKeyBase = 256;
inline int named_key(ImGuiKey k) { return kNamedKeyBase + k; }

class ImGuiSession {
 public:
  ImGuiSession(int width, int height);   // needs a current GL 3.3 context
  ~ImGuiSession();
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;

  ImGuiIO& io();
  ImGuiContext* context() const { return ctx_; }
  void new_frame();
  // Renders the frame's draw data over a cleared framebuffer.
  void render();

 private:
  ImGuiContext* ctx_ = nullptr;
  int width_, height_;
};

// The dark theme the snapshots were taken with (tests change one colour of it
// to prove a snapshot notices).
void apply_skyisle_style(ImGuiStyle& style);

}  // namespace skyisle::app::ui
