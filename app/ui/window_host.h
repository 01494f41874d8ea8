// app/ui/window_host.h — `skyisle gui`: the same UiApp in a GLFW window (window
// mode). The UI is still rendered by OSMesa (one GL implementation, so
// libGL and libOSMesa never fight over the gl* symbols) and each frame's pixels
// are put into the window with XPutImage; GLFW provides the window and input.
#pragma once
#include <string>

namespace skyisle::app::ui {

struct WindowOptions {
  std::string open;          // scenario .json, replay .skyrep or run folder ("" = new scenario)
  int width = 1600, height = 900;
  int frames = 0;            // > 0: close after this many frames (tests)
  std::string screenshot;    // with frames: PNG of the window contents read back from X
};

// Throws std::runtime_error with a clear message when there is no display
// ("no display: set DISPLAY or use skyisle edit --script for headless sessions")
// or when the build has no window mode.
void run_window(const WindowOptions& opt);

}  // namespace skyisle::app::ui
