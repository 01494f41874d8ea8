// app/cmd_edit.cpp — `skyisle edit`: the ImGui interface off-screen.
//   skyisle edit [SCENARIO] --script SCRIPT.json [--frames DIR] [--video OUT.mp4] [--save OUT.json]
//   skyisle edit --replay F [...]     skyisle edit --run DIR [...]
// The script drives the real UI (app/ui/ui_script.h); screenshots go to --frames,
// every frame of the session to --video (render/video_writer.h, like replays).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/size_arg.h"
#include "app/ui/ui_app.h"
#include "app/ui/ui_script.h"
#include "render/camera.h"
#include "render/png_writer.h"
#include "render/video_writer.h"

namespace skyisle::app {

void add_edit_command(CLI::App& app, CommandResult& result) {
  struct Opts {
    std::string scenario, script, frames, save, video, size = "1600x900", replay, run;
    double fps = 30.0;
    bool every_frame = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("edit", "Run the editor / replay viewer / dashboard off-screen, driven by a UI script");
  cmd->add_option("scenario", o->scenario, "Scenario JSON to open in the editor");
  cmd->add_option("--script", o->script, "UI script (JSON steps; see README 'UI scripts')");
  cmd->add_option("--frames", o->frames, "Folder for screenshots (created)");
  cmd->add_flag("--every-frame", o->every_frame, "Also write every frame to --frames");
  cmd->add_option("--save", o->save, "Save the edited scenario here when the script ends");
  cmd->add_option("--video", o->video, "Record every frame of the session as OUT.mp4 or OUT.gif (needs ffmpeg)");
  cmd->add_option("--fps", o->fps, "Frame rate of --video")->capture_default_str()->check(CLI::Range(1.0, 240.0));
  cmd->footer(
      "Example: skyisle edit scenarios/default.json --script tests/ui/undo_redo.json --frames shots --video "
      "session.mp4\nA scenario with problems opens and lists them in the Problems panel. UI script steps: "
      "tests/ui/README.md.");
  cmd->add_option("--size", o->size, "Display size WxH")->capture_default_str();
  cmd->add_option("--replay", o->replay, "Open a .skyrep in the replay viewer");
  cmd->add_option("--run", o->run, "Open a training run folder in the dashboard");
  cmd->callback([o, &result] {
    const auto [w, h] = size_arg_or_throw(o->size);
    if (o->script.empty() && o->frames.empty() && o->save.empty() && o->video.empty())
      throw CliError(
          "edit: nothing to do: give --script SCRIPT.json (and --frames DIR / --video OUT.mp4 / --save OUT.json), "
          "or --frames DIR for one frame of what is opened; `skyisle gui` opens a window",
          2);
    std::unique_ptr<ui::HeadlessUi> hui;
    try {
      hui = std::make_unique<ui::HeadlessUi>(w, h);
    } catch (const std::exception& e) {
      throw CliError(std::string("edit: cannot start the off-screen UI: ") + e.what());
    }
    ui::UiApp& a = hui->app();
    // A scenario with problems opens (they are listed in the Problems panel);
    // only a file that is not there at all stops the session.
    if (!o->scenario.empty() && !a.editor.open(o->scenario) && !std::filesystem::exists(o->scenario))
      throw CliError("edit: " + a.editor.status);
    if (!o->replay.empty()) {
      if (!a.replay.open(o->replay)) throw CliError(a.replay.status());
      a.request_mode(ui::Mode::Replay);
    }
    if (!o->run.empty()) {
      if (!a.dashboard.add_run(o->run)) throw CliError(a.dashboard.status());
      a.request_mode(ui::Mode::Dashboard);
    }
    std::unique_ptr<render::VideoWriter> video;
    if (!o->video.empty()) {
      try {
        video = std::make_unique<render::VideoWriter>(o->video, w, h, o->fps);
      } catch (const std::exception& e) {
        throw CliError(std::string("edit: --video: ") + e.what());
      }
    }
    ui::ScriptOptions sopt{o->frames, o->every_frame, {}};
    if (video) sopt.on_frame = [&video](const render::Image& img) { video->add_frame(img); };
    ui::ScriptRunner runner(*hui, sopt);
    size_t steps = 0;
    try {
      nlohmann::json script = nlohmann::json::array();
      if (!o->script.empty()) script = ui::load_script(o->script);
      steps = script.size();
      runner.run(script, o->script.empty() ? "<no script>" : o->script);
    } catch (const ui::ScriptError& e) {
      throw CliError(e.what());  // the unfinished video is abandoned (no file left)
    } catch (const std::exception& e) {
      throw CliError(std::string("edit: ") + e.what());
    }
    if (o->script.empty() && !o->frames.empty()) {
      // No script: one settled frame of whatever was opened.
      hui->frame();
      render::Image img;
      hui->capture(img);
      render::write_png((std::filesystem::path(o->frames) / "frame.png").string(), img);
    }
    int video_frames = 0;
    if (video) {
      try {
        video_frames = video->frames();
        video->finish();
      } catch (const std::exception& e) {
        throw CliError(std::string("edit: --video: ") + e.what());
      }
    }
    if (!o->save.empty() && !a.editor.save(o->save)) throw CliError("edit: --save: " + a.editor.status);
    std::string shots = std::to_string(runner.screenshots().size()) + " screenshot(s)";
    if (!o->frames.empty()) shots += " in " + o->frames;
    if (runner.skipped_screenshots() > 0)
      shots = std::to_string(runner.skipped_screenshots()) + " screenshot step(s) not written (no --frames)";
    std::printf("edit: %zu step(s), %ld frame(s) at %dx%d, %s%s%s\n", steps, hui->frames(), w, h, shots.c_str(),
                video ? (", video " + o->video + " (" + std::to_string(video_frames) + " frames)").c_str() : "",
                o->save.empty() ? "" : (", saved " + o->save).c_str());
    result.exit_code = 0;
  });
}

}  // namespace skyisle::app
