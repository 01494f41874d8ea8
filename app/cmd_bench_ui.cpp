// app/cmd_bench_ui.cpp — `skyisle bench ui [--size WxH] [--frames N] [--repeat R]
// [--scenario F]`: full editor frames/s off-screen (ImGui widgets, arena canvas,
// GL draw on llvmpipe, readback into an Image), target >= 30 frames/s
// at 1600x900 (README "Performance"). The mouse sweeps the canvas so hover state changes every
// frame. Median over repeats.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "app/commands.h"
#include "app/size_arg.h"
#include "app/statistics.h"
#include "app/ui/ui_app.h"
#include "render/camera.h"

namespace skyisle::app {

void add_bench_ui_command(CLI::App& bench, CommandResult& result) {
  struct Opts {
    std::string size = "1600x900", scenario;
    int frames = 120, repeat = 5;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = bench.add_subcommand("ui", "Editor UI frames/s off-screen (target >= 30 at 1600x900)");
  cmd->footer("Example: skyisle bench ui --size 1600x900 --frames 120");
  cmd->add_option("--size", o->size, "Display size WxH")->capture_default_str();
  cmd->add_option("--frames", o->frames, "Frames per repeat")->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "Repeats (median reported)")->capture_default_str();
  cmd->add_option("--scenario", o->scenario, "Scenario to edit (default: three islands of each primitive)");
  cmd->callback([o, &result] {
    const auto [w, h] = size_arg_or_throw(o->size);
    if (o->frames < 1 || o->repeat < 1) throw CliError("bench ui: --frames and --repeat must be >= 1", 2);
    ui::HeadlessUi hui(w, h);
    ui::EditorState& ed = hui.app().editor;
    if (!o->scenario.empty()) {
      if (!ed.open(o->scenario)) throw CliError(ed.status);
    } else {
      ed.add_island(sim::IslandShape::Rectangle);
      ed.add_island(sim::IslandShape::Ellipse);
      ed.add_island(sim::IslandShape::Triangle);
      ed.scenario.islands[1].center = {250, 120};
      ed.scenario.islands[2].center = {560, 380};
      ed.scenario.islands[0].quasi = 0.2;
      ed.commit();
    }
    render::Image img;
    for (int i = 0; i < 5; ++i) hui.frame();   // warm-up: fonts, buffers
    std::vector<double> fps;
    for (int r = 0; r < o->repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < o->frames; ++f) {
        const float t = float(f) / float(o->frames);
        hui.io().MousePos = ImVec2(float(w) * (0.25f + 0.5f * t), float(h) * (0.3f + 0.3f * t));
        hui.frame();
        hui.capture(img);
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fps.push_back(double(o->frames) / s);
    }
    std::sort(fps.begin(), fps.end());
    const double mid = median(fps);
    std::printf("bench ui: %dx%d editor, %d frames x %d repeats: median %.1f frames/s (min %.1f, max %.1f); target >= 30: %s\n",
                w, h, o->frames, o->repeat, mid, fps.front(), fps.back(), mid >= 30.0 ? "met" : "NOT met");
    result.exit_code = 0;
  });
}

}  // namespace skyisle::app
