// app/cmd_render.cpp — `skyisle render`:
//   skyisle render REPLAY.skyrep --out DIR [--every K] [--from A --to B]
//          [--size WxH] [--video OUT.mp4|OUT.gif] [--fps F] [--zoom X,Y,W,H] [--labels]
//   skyisle render SCENARIO.json --out FILE.png [--size WxH] [--seed S] [--zoom ...]
// Every bad input (truncated/corrupted replay, bad --size, unwritable folder,
// missing ffmpeg) is a CliError: one line naming the file or option, exit 1.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/frame_options.h"
#include "app/size_arg.h"
#include "app/scenario_arg.h"
#include "render/camera.h"
#include "render/png_writer.h"
#include "render/replay_renderer.h"
#include "sim/recording/recording.h"

namespace skyisle::app {
namespace {

struct RenderCliOptions {
  std::string input, out, video, size = "1280x720", zoom;
  int every = 1, from = 0, to = -1;
  double fps = 30;
  uint64_t seed = 1;
  bool labels = false;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A bar on a terminal; plain "rendered k/n frames" lines at each tenth otherwise
// (logs and CI stay readable).
render::RenderProgress progress_printer() {
  const bool tty = ::isatty(fileno(stderr));
  return [tty, last_tenth = -1](int done, int total) mutable {
    if (tty) {
      const int width = 30, fill = total > 0 ? done * width / total : width;
      std::fprintf(stderr, "\r[%.*s%*s] %d/%d frames", fill, "##############################", width - fill, "",
                   done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else {
      int tenth = total > 0 ? done * 10 / total : 10;
      if (tenth != last_tenth || done == total) {
        if (tenth != last_tenth) std::fprintf(stderr, "rendered %d/%d frames\n", done, total);
        last_tenth = tenth;
      }
    }
  };
}

void run_render(const RenderCliOptions& o) {
  const auto [w, h] = size_arg_or_throw(o.size);
  std::optional<render::Region> zoom;
  try {
    if (!o.zoom.empty()) zoom = render::parse_region(o.zoom, "--zoom");
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what());
  }
  if (ends_with(o.input, ".json")) {
    // Authoring preview: the scenario's initial state (Arena::reset(seed)).
    if (o.out.empty() || !ends_with(o.out, ".png"))
      throw CliError("--out: a scenario renders to one still: give --out FILE.png");
    sim::Scenario s = load_scenario_or_throw(o.input);
    std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
    try {
      render::ensure_output_dir(parent.empty() ? "." : parent.string());
      render::write_png(o.out, render::render_initial_state(s, o.seed, w, h, zoom));
    } catch (const std::runtime_error& e) {
      throw CliError(e.what());
    }
    std::printf("wrote %s (%dx%d, initial state, seed %llu)\n", o.out.c_str(), w, h,
                static_cast<unsigned long long>(o.seed));
    return;
  }
  if (o.out.empty() && o.video.empty()) throw CliError("--out: give a frames folder (and/or --video OUT.mp4)");
  sim::Recording replay;
  try {
    replay = sim::read_recording(o.input);
  } catch (const sim::RecordingError& e) {
    throw CliError(e.what());
  }
  render::RenderOptions ro = frame_options(w, h, o.every, o.fps);
  ro.from = o.from;
  ro.to = o.to;
  ro.zoom = zoom;
  ro.labels = o.labels;
  ro.frames_dir = o.out;
  ro.video_path = o.video;
  render::RenderReport rep;
  try {
    rep = render::render_replay_to_frames(replay, ro, progress_printer());
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  std::printf("rendered %d frames (%dx%d) in %.2f s (%.1f frames/s)", rep.frames, w, h, rep.seconds,
              rep.seconds > 0 ? rep.frames / rep.seconds : 0.0);
  if (rep.pngs > 0) std::printf("; PNGs in %s", o.out.c_str());
  if (rep.video_frames > 0) std::printf("; video %s (%d frames at %g fps)", o.video.c_str(), rep.video_frames, o.fps);
  std::printf("\n");
}

}  // namespace

void add_render_command(CLI::App& app, CommandResult& result) {
  (void)result;
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* c = app.add_subcommand(
      "render", "Render a replay to PNG frames / video, or a scenario's initial state to a PNG (off-screen, OSMesa)");
  c->footer("Example: skyisle render battle.skyrep --out frames --video battle.mp4 --every 2\n"
            "         skyisle render scenarios/default.json --out default.png");
  c->add_option("input", o->input, "REPLAY.skyrep or SCENARIO.json")->required();
  c->add_option("--out", o->out, "Frames folder (replay: DIR/frame_000123.png) or FILE.png (scenario)");
  c->add_option("--every", o->every, "Draw every K-th frame (the last frame is always drawn)")->capture_default_str();
  c->add_option("--from", o->from, "First frame")->capture_default_str();
  c->add_option("--to", o->to, "Last frame, inclusive (-1: the last)")->capture_default_str();
  c->add_option("--size", o->size, "Output size WxH")->capture_default_str();
  c->add_option("--video", o->video, "Also write a video through ffmpeg: OUT.mp4 (H.264) or OUT.gif");
  c->add_option("--fps", o->fps, "Video frame rate")->capture_default_str();
  c->add_option("--zoom", o->zoom, "Map region X,Y,W,H (map units) instead of the whole map");
  c->add_flag("--labels", o->labels, "Label each unit with its type letter and index (F3, R1)");
  c->add_option("--seed", o->seed, "Scenario still: Arena::reset seed")->capture_default_str();
  c->callback([o] { run_render(*o); });
}

}  // namespace skyisle::app
