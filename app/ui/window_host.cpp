// app/ui/window_host.cpp — see window_host.h.
#include "app/ui/window_host.h"

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <vector>
#include <filesystem>
#include <stdexcept>

#include "app/ui/ui_app.h"
#include "render/png_writer.h"

#if SKYISLE_HAVE_GLFW
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#endif

namespace skyisle::app::ui {

namespace {
constexpr const char* kNoDisplay = "no display: set DISPLAY or use skyisle edit --script for headless sessions";

void open_into(UiApp& app, const std::string& what) {
  if (what.empty()) return;
  namespace fs = std::filesystem;
  if (fs::is_directory(what)) {
    if (!app.dashboard.add_run(what)) throw std::runtime_error(app.dashboard.status());
    app.request_mode(Mode::Dashboard);
  } else if (what.ends_with(".skyrep")) {
    if (!app.replay.open(what)) throw std::runtime_error(app.replay.status());
    app.request_mode(Mode::Replay);
  } else if (!app.editor.open(what) && !fs::exists(what)) {
    // A scenario with problems opens and lists them in the Problems panel;
    // only a missing file is an error.
    throw std::runtime_error(app.editor.status);
  }
}
}  // namespace

#if SKYISLE_HAVE_GLFW
namespace {

// Mouse and key events in arrival order. This ImGui reads button and key
// state once per frame, so a press and release inside one frame (an instant
// click, as `xdotool click` sends) would never be seen: events are applied
// frame by frame, and a frame stops before a second change of the same button
// or key, or before a move that follows a button change.
struct InputEvent {
  enum Kind : uint8_t { Move, Button, Key } kind;
  int code = 0;        // button or mapped key
  bool down = false;
  float x = 0, y = 0;  // Move
  int mods = 0;        // Key
};

struct WindowInput {
  ImGuiIO* io = nullptr;
  std::deque<InputEvent> queue;

  void apply_frame() {
    bool button_changed[5] = {};
    bool any_button = false;
    std::vector<int> keys_changed;
    while (!queue.empty()) {
      const InputEvent& e = queue.front();
      if (e.kind == InputEvent::Move) {
        if (any_button) break;
        io->MousePos = ImVec2(e.x, e.y);
      } else if (e.kind == InputEvent::Button) {
        if (button_changed[e.code]) break;
        if (io->MouseDown[e.code] != e.down) button_changed[e.code] = any_button = true;
        io->MouseDown[e.code] = e.down;
      } else {
        if (std::find(keys_changed.begin(), keys_changed.end(), e.code) != keys_changed.end()) break;
        io->KeyCtrl = e.mods & GLFW_MOD_CONTROL;
        io->KeyShift = e.mods & GLFW_MOD_SHIFT;
        io->KeyAlt = e.mods & GLFW_MOD_ALT;
        if (e.code >= 0) {
          if (io->KeysDown[e.code] != e.down) keys_changed.push_back(e.code);
          io->KeysDown[e.code] = e.down;
        }
      }
      queue.pop_front();
    }
  }
};

int map_key(int glfw_key) {
  if (glfw_key >= GLFW_KEY_A && glfw_key <= GLFW_KEY_Z) return glfw_key;   // ASCII, as our KeysDown layout
  switch (glfw_key) {
    case GLFW_KEY_TAB: return named_key(ImGuiKey_Tab);
    case GLFW_KEY_LEFT: return named_key(ImGuiKey_LeftArrow);
    case GLFW_KEY_RIGHT: return named_key(ImGuiKey_RightArrow);
    case GLFW_KEY_UP: return named_key(ImGuiKey_UpArrow);
    case GLFW_KEY_DOWN: return named_key(ImGuiKey_DownArrow);
    case GLFW_KEY_PAGE_UP: return named_key(ImGuiKey_PageUp);
    case GLFW_KEY_PAGE_DOWN: return named_key(ImGuiKey_PageDown);
    case GLFW_KEY_HOME: return named_key(ImGuiKey_Home);
    case GLFW_KEY_END: return named_key(ImGuiKey_End);
    case GLFW_KEY_INSERT: return named_key(ImGuiKey_Insert);
    case GLFW_KEY_DELETE: return named_key(ImGuiKey_Delete);
    case GLFW_KEY_BACKSPACE: return named_key(ImGuiKey_Backspace);
    case GLFW_KEY_SPACE: return named_key(ImGuiKey_Space);
    case GLFW_KEY_ENTER: return named_key(ImGuiKey_Enter);
    case GLFW_KEY_ESCAPE: return named_key(ImGuiKey_Escape);
    case GLFW_KEY_KP_ENTER: return named_key(ImGuiKey_KeyPadEnter);
    default: return -1;
  }
}

WindowInput& input_of(GLFWwindow* w) { return *static_cast<WindowInput*>(glfwGetWindowUserPointer(w)); }
ImGuiIO& io_of(GLFWwindow* w) { return *input_of(w).io; }

}  // namespace

void run_window(const WindowOptions& opt) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) throw std::runtime_error(kNoDisplay);
  if (!glfwInit()) throw std::runtime_error(std::string(kNoDisplay) + " (GLFW could not open " + display + ")");
  struct GlfwGuard { ~GlfwGuard() { glfwTerminate(); } } guard;
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);   // pixels come from OSMesa
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  GLFWwindow* win = glfwCreateWindow(opt.width, opt.height, "skyisle", nullptr, nullptr);
  if (!win) throw std::runtime_error("gui: cannot create a " + std::to_string(opt.width) + "x" + std::to_string(opt.height) + " window");
  HeadlessUi ui(opt.width, opt.height);
  open_into(ui.app(), opt.open);
  WindowInput input;
  input.io = &ui.io();
  glfwSetWindowUserPointer(win, &input);
  glfwSetCursorPosCallback(win, [](GLFWwindow* w, double x, double y) {
    input_of(w).queue.push_back({InputEvent::Move, 0, false, float(x), float(y), 0});
  });
  glfwSetMouseButtonCallback(win, [](GLFWwindow* w, int b, int action, int) {
    if (b >= 0 && b < 5) input_of(w).queue.push_back({InputEvent::Button, b, action != GLFW_RELEASE, 0, 0, 0});
  });
  glfwSetScrollCallback(win, [](GLFWwindow* w, double dx, double dy) {
    io_of(w).MouseWheelH += float(dx);
    io_of(w).MouseWheel += float(dy);
  });
  glfwSetCharCallback(win, [](GLFWwindow* w, unsigned int c) { io_of(w).AddInputCharacter(c); });
  glfwSetKeyCallback(win, [](GLFWwindow* w, int key, int, int action, int mods) {
    if (action == GLFW_REPEAT) return;
    input_of(w).queue.push_back({InputEvent::Key, map_key(key), action != GLFW_RELEASE, 0, 0, mods});
  });

  Display* dpy = glfwGetX11Display();
  const Window xwin = glfwGetX11Window(win);
  GC gc = XCreateGC(dpy, xwin, 0, nullptr);
  const int screen = DefaultScreen(dpy);
  std::vector<char> bgra(size_t(opt.width) * size_t(opt.height) * 4);
  XImage* img = XCreateImage(dpy, DefaultVisual(dpy, screen), unsigned(DefaultDepth(dpy, screen)), ZPixmap, 0,
                             bgra.data(), unsigned(opt.width), unsigned(opt.height), 32, 0);
  render::Image frame;
  int n = 0;
  while (!glfwWindowShouldClose(win)) {
    glfwPollEvents();
    input.apply_frame();
    ui.frame();
    ui.capture(frame);
    // RGBA -> the X server's 24-bit TrueColor layout (BGRX in memory).
    for (size_t i = 0; i < frame.rgba.size(); i += 4) {
      bgra[i] = char(frame.rgba[i + 2]);
      bgra[i + 1] = char(frame.rgba[i + 1]);
      bgra[i + 2] = char(frame.rgba[i]);
      bgra[i + 3] = 0;
    }
    XPutImage(dpy, xwin, gc, img, 0, 0, 0, 0, unsigned(opt.width), unsigned(opt.height));
    XSync(dpy, False);
    ++n;
    if (opt.frames > 0 && n >= opt.frames) break;
  }
  if (!opt.screenshot.empty()) {
    // Read the window back from the X server: proves the pixels reached the window.
    XImage* shot = XGetImage(dpy, xwin, 0, 0, unsigned(opt.width), unsigned(opt.height), AllPlanes, ZPixmap);
    if (!shot) throw std::runtime_error("gui: --screenshot: XGetImage failed");
    render::Image out(opt.width, opt.height);
    for (int y = 0; y < opt.height; ++y)
      for (int x = 0; x < opt.width; ++x) {
        const unsigned long p = XGetPixel(shot, x, y);
        uint8_t* o = out.pixel(x, y);
        o[0] = uint8_t((p >> 16) & 0xff);
        o[1] = uint8_t((p >> 8) & 0xff);
        o[2] = uint8_t(p & 0xff);
        o[3] = 255;
      }
    XDestroyImage(shot);
    render::write_png(opt.screenshot, out);
  }
  img->data = nullptr;   // owned by `bgra`
  XDestroyImage(img);
  XFreeGC(dpy, gc);
  glfwDestroyWindow(win);
}
#else
void run_window(const WindowOptions&) {
  throw std::runtime_error("gui: this skyisle was built without window mode (configure with -DSKYISLE_GUI_WINDOW=ON); "
                           "use skyisle edit --script for headless sessions");
}
#endif

}  // namespace skyisle::app::ui
