// tests/fuzz/fuzz_editor.cpp — libFuzzer harness for the scenario editor: the
// bytes are opened as a scenario file the way `skyisle edit FILE --script S`
// does (a file that fails validation opens so it can be mended, tests/ui/README.md
// "Scenarios that fail validation") and the editor's first frames are drawn
// headless, with a click, a drag and an undo on the canvas. Whatever the file
// holds: no ImGui assertion, crash or sanitizer report. One off-screen UI (an
// OSMesa context and an ImGui context, costly to make) serves every input; the
// editor state is new for each.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/ui/ui_app.h"
#include "app/ui/ui_script.h"

namespace {

namespace ui = skyisle::app::ui;

// 640x360: the viewport panel is x 360..560, y 62..190 (app/ui/layout.h).
constexpr int kWidth = 640, kHeight = 360;

const nlohmann::json& first_frames() {
  static const nlohmann::json steps = nlohmann::json::parse(R"([
    {"wait": 2},
    {"click": [460, 126]},
    {"drag": {"from": [460, 126], "to": [480, 140], "steps": 2}},
    {"key": "Ctrl+Z"}
  ])");
  return steps;
}

ui::HeadlessUi* g_ui = nullptr;  // made once in LLVMFuzzerInitialize, lives for the process

}  // namespace

// Mesa's software rasterizer keeps a few hundred bytes of its own per context
// and frame that LeakSanitizer cannot see referenced (libOSMesa is not ours, and
// is not instrumented); leaks in our code are still reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_ui = new ui::HeadlessUi(kWidth, kHeight);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ui::HeadlessUi* hui = g_ui;
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("skyisle_fuzz_editor_" + std::to_string(::getpid()) + ".json"))
          .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  hui->app().editor = ui::EditorState();
  hui->app().request_mode(ui::Mode::Editor);
  hui->app().editor.open(path);  // false: not a scenario at all; the Problems panel says why
  ui::ScriptRunner runner(*hui, ui::ScriptOptions{});
  try {
    runner.run(first_frames(), "fuzz_editor");
  } catch (const ui::ScriptError&) {
    // A step the screen did not allow is the script's matter, not a crash.
  }
  return 0;
}
