// app/cmd_edit.cpp — `skyisle edit`: the ImGui interface off-screen (issue 5).
//   skyisle edit [SCENARIO] --script SCRIPT.json [--frames DIR] [--save OUT.json] [--size 1600x900]
//   skyisle edit --replay F [...]     skyisle edit --run DIR [...]
// The script drives the real UI (app/ui/ui_script.h); screenshots go to --frames.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/ui/ui_app.h"
#include "app/ui/ui_script.h"
#include "render/camera.h"
#include "render/png_writer.h"

namespace skyisle::app {

void add_edit_command(CLI::App& app, CommandResult& result) {
  struct Opts {
    std::string scenario, script, frames, save, size = "1600x900", replay, run;
    bool every_frame = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("edit", "Run the editor / replay viewer / dashboard off-screen, driven by a UI script");
  cmd->add_option("scenario", o->scenario, "Scenario JSON to open in the editor");
  cmd->add_option("--script", o->script, "UI script (JSON steps; see README 'UI scripts')");
  cmd->add_option("--frames", o->frames, "Folder for screenshots (created)");
  cmd->add_flag("--every-frame", o->every_frame, "Also write every frame to --frames");
  cmd->add_option("--save", o->save, "Save the edited scenario here when the script ends");
  cmd->add_option("--size", o->size, "Display size WxH")->capture_default_str();
  cmd->add_option("--replay", o->replay, "Open a .skyrep in the replay viewer");
  cmd->add_option("--run", o->run, "Open a training run folder in the dashboard");
  cmd->callback([o, &result] {
    int w = 0, h = 0;
    try {
      render::parse_size(o->size, "--size", &w, &h);
    } catch (const std::exception& e) {
      throw CliError(e.what(), 2);
    }
    std::unique_ptr<ui::HeadlessUi> hui;
    try {
      hui = std::make_unique<ui::HeadlessUi>(w, h);
    } catch (const std::exception& e) {
      throw CliError(std::string("edit: cannot start the off-screen UI: ") + e.what());
    }
    ui::UiApp& a = hui->app();
    if (!o->scenario.empty() && !a.editor.open(o->scenario)) throw CliError(a.editor.status);
    if (!o->replay.empty()) {
      if (!a.replay.open(o->replay)) throw CliError(a.replay.status());
      a.request_mode(ui::Mode::Replay);
    }
    if (!o->run.empty()) {
      if (!a.dashboard.add_run(o->run)) throw CliError(a.dashboard.status());
      a.request_mode(ui::Mode::Dashboard);
    }
    ui::ScriptRunner runner(*hui, {o->frames, o->every_frame});
    size_t steps = 0;
    try {
      nlohmann::json script = nlohmann::json::array();
      if (!o->script.empty()) script = ui::load_script(o->script);
      steps = script.size();
      runner.run(script, o->script.empty() ? "<no script>" : o->script);
    } catch (const ui::ScriptError& e) {
      throw CliError(e.what());
    }
    if (o->script.empty() && !o->frames.empty()) {
      // No script: one settled frame of whatever was opened.
      hui->frame();
      render::Image img;
      hui->capture(img);
      render::write_png((std::filesystem::path(o->frames) / "frame.png").string(), img);
    }
    if (!o->save.empty() && !a.editor.save(o->save)) throw CliError("edit: --save: " + a.editor.status);
    std::printf("edit: %zu step(s), %ld frame(s) at %dx%d, %zu screenshot(s)%s%s\n", steps, hui->frames(), w, h,
                runner.screenshots().size(), o->frames.empty() ? "" : (" in " + o->frames).c_str(),
                o->save.empty() ? "" : (", saved " + o->save).c_str());
    result.exit_code = 0;
  });
}

}  // namespace skyisle::app
