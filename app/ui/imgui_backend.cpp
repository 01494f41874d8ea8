// app/ui/imgui_backend.cpp — see imgui_backend.h.
#include "app/ui/imgui_backend.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <imgui_impl_opengl3.h>

#include <stdexcept>

namespace skyisle::app::ui {

ImGuiSession::ImGuiSession(int width, int height) : width_(width), height_(height) {
  IMGUI_CHECKVERSION();
  ctx_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;   // no state carried between sessions
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(float(width), float(height));
  io.DeltaTime = 1.0f / 60.0f;
  io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  io.ConfigInputTextCursorBlink = false;   // a blinking caret would make frames time-dependent
  io.MouseDoubleClickTime = 0.30f;
  io.KeyMap[ImGuiKey_A] = 'A';
  io.KeyMap[ImGuiKey_C] = 'C';
  io.KeyMap[ImGuiKey_V] = 'V';
  io.KeyMap[ImGuiKey_X] = 'X';
  io.KeyMap[ImGuiKey_Y] = 'Y';
  io.KeyMap[ImGuiKey_Z] = 'Z';
  for (int k = ImGuiKey_Tab; k <= ImGuiKey_KeyPadEnter; ++k) io.KeyMap[k] = named_key(k);
  io.Fonts->AddFontDefault();   // ProggyClean, embedded in imgui itself
  apply_skyisle_style(ImGui::GetStyle());
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui::DestroyContext(ctx_);
    throw std::runtime_error("imgui: the OpenGL3 backend failed to initialise (GL 3.3 core needed)");
  }
}

ImGuiSession::~ImGuiSession() {
  ImGui::SetCurrentContext(ctx_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(ctx_);
}

ImGuiIO& ImGuiSession::io() {
  ImGui::SetCurrentContext(ctx_);
  return ImGui::GetIO();
}

void ImGuiSession::new_frame() {
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(width_), float(height_));
  io.DeltaTime = 1.0f / 60.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
}

void ImGuiSession::render() {
  ImGui::SetCurrentContext(ctx_);
  ImGui::Render();
  glViewport(0, 0, width_, height_);
  glClearColor(0.06f, 0.09f, 0.13f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void apply_skyisle_style(ImGuiStyle& style) {
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 0.0f;
  style.FrameRounding = 2.0f;
  style.WindowBorderSize = 1.0f;
  style.Colors[ImGuiCol_WindowBg] = ImVec4(0.09f, 0.11f, 0.14f, 1.0f);
  style.Colors[ImGuiCol_TitleBgActive] = ImVec4(0.13f, 0.27f, 0.42f, 1.0f);
  style.Colors[ImGuiCol_Header] = ImVec4(0.20f, 0.38f, 0.58f, 0.55f);
}

}  // namespace skyisle::app::ui
