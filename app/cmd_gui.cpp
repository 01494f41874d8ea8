// app/cmd_gui.cpp — `skyisle gui [SCENARIO|REPLAY|RUN_DIR]`: the interface in a
// window where a display exists. --frames N --screenshot FILE close it
// after N frames and save what the window showed (the Xvfb test).
#include <CLI/CLI.hpp>

#include <memory>

#include "app/commands.h"
#include "app/size_arg.h"
#include "app/ui/window_host.h"
#include "render/camera.h"

namespace skyisle::app {

void add_gui_command(CLI::App& app, CommandResult& result) {
  struct Opts {
    ui::WindowOptions w;
    std::string size = "1600x900";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("gui", "Open the editor / replay viewer / dashboard in a window (needs DISPLAY)");
  cmd->footer("Example: skyisle gui scenarios/default.json   (skyisle gui battle.skyrep, skyisle gui runs/r1)");
  cmd->add_option("file", o->w.open, "Scenario .json, replay .skyrep or training run folder");
  cmd->add_option("--size", o->size, "Window size WxH")->capture_default_str();
  cmd->add_option("--frames", o->w.frames, "Close after N frames (0 = run until closed)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--screenshot", o->w.screenshot, "With --frames: save the window contents as PNG");
  cmd->callback([o, &result] {
    const PixelSize size = size_arg_or_throw(o->size);
    o->w.width = size.width;
    o->w.height = size.height;
    if (!o->w.screenshot.empty() && o->w.frames <= 0) throw CliError("gui: --screenshot needs --frames N", 2);
    try {
      ui::run_window(o->w);
    } catch (const std::exception& e) {
      throw CliError(e.what());
    }
    result.exit_code = 0;
  });
}

}  // namespace skyisle::app
