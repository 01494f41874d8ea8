// app/cmd_bench_render.cpp — `skyisle bench render [--size WxH] [--frames N]
// [--repeat R]`: arena frames/s through the whole off-screen path (scene build,
// one VBO upload, draw, readback into an Image), target >= 60 frames/s at
// 1280x720 on llvmpipe. The battle advances between frames (rule vs rule) but
// the simulation step is not timed. Median over repeats.
//
// `skyisle bench render --replay R.skyrep [--out DIR] [--video OUT.mp4]`: the
// `render` command's whole path (read the replay, draw, encode, write, wait for
// ffmpeg), timed from its start to the last byte written; frames/s median over
// repeats, with the seconds each stage took in the median run. Without --out
// and --video it runs PNG frames, video, and both at once, into a scratch folder
// that is removed afterwards. --baseline also runs each case the way `render`
// first worked (all on the GL thread, stb_image_write's PNG encoder, x264
// preset veryfast, RGBA frames piped to ffmpeg), interleaved with the current path, and prints the ratio.
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/frame_options.h"
#include "app/size_arg.h"
#include "app/scenario_arg.h"
#include "app/statistics.h"
#include "render/frame_renderer.h"
#include "render/replay_renderer.h"
#include "render/video_writer.h"
#include "sim/recording/recording.h"
#include "sim/world/arena.h"
#include "sim/policy/policy.h"

namespace skyisle::app {
namespace {

struct BenchRenderOptions {
  std::string size = "1280x720", scenario;
  int frames = 300, repeat = 0, warmup_steps = 60;  // repeat 0: 5 (GL pass) or 3 (--replay)
  std::string replay, out, video;
  int every = 1;
  double fps = 30;
  bool baseline = false;
  int threads = -1, png_level = -1;
  std::string preset;
};

// One `render REPLAY` job as the command runs it, start to last byte written.
struct ReplayRun {
  double seconds = 0;
  double cpu_seconds = 0;  // this process and its waited-for children (ffmpeg)
  render::RenderReport report;
};

double cpu_seconds_used() {
  double total = 0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    total += double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return total;
}

ReplayRun run_replay_job(const std::string& replay_path, const render::RenderOptions& base) {
  auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds_used();
  sim::Recording replay;
  try {
    replay = sim::read_recording(replay_path);
  } catch (const sim::RecordingError& e) {
    throw CliError(e.what());
  }
  ReplayRun r;
  try {
    r.report = render::render_replay_to_frames(replay, base);
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = cpu_seconds_used() - cpu0;
  return r;
}

struct CaseResult {
  double fps = 0;
  int frames = 0;
  ReplayRun median;
};

void print_case(const std::string& label, const CaseResult& c, const std::vector<double>& fps, double target) {
  std::printf("  %-14s %d frames: %.1f frames/s median (min %.1f, max %.1f) of %zu", label.c_str(), c.frames, c.fps,
              *std::min_element(fps.begin(), fps.end()), *std::max_element(fps.begin(), fps.end()), fps.size());
  if (target > 0) std::printf("; target >= %.0f: %s", target, c.fps >= target ? "met" : "NOT met");
  std::printf("\n");
  const render::StageTimes& s = c.median.report.stages;
  auto ms = [&](double sec) { return 1000.0 * sec / std::max(c.frames, 1); };
  std::printf("  %-14s median run: %.2f s wall, %.2f CPU-s (%.1f CPU-ms/frame, process + ffmpeg)\n", "",
              c.median.seconds, c.median.cpu_seconds, 1000.0 * c.median.cpu_seconds / std::max(c.frames, 1));
  std::printf("  %-14s stage ms/frame: build %.2f, GL draw %.2f, readback %.2f, "
              "encode %.2f, write %.2f; video finish %.0f ms\n",
              "", ms(s.build), ms(s.draw), ms(s.readback), ms(s.encode), ms(s.write),
              1000.0 * s.finish);
}

// Repeats `ro` (and, with --baseline, the baseline options right after each
// run, so both see the same machine load); prints medians and the ratio.
void bench_replay_case(const std::string& label, const BenchRenderOptions& o, const render::RenderOptions& ro,
                       double target) {
  render::RenderOptions base = ro;
  base.encode_threads = 0;
  base.png = render::PngOptions::stb_baseline();
  base.x264_preset = "veryfast";
  base.video_yuv = false;
  std::vector<ReplayRun> runs, base_runs;
  for (int r = 0; r < o.repeat; ++r) {
    runs.push_back(run_replay_job(o.replay, ro));
    if (o.baseline) base_runs.push_back(run_replay_job(o.replay, base));
  }
  auto summarise = [](std::vector<ReplayRun> v, std::vector<double>& fps) {
    std::sort(v.begin(), v.end(), [](const ReplayRun& a, const ReplayRun& b) { return a.seconds < b.seconds; });
    CaseResult c;
    c.median = v[v.size() / 2];
    c.frames = c.median.report.frames;
    for (const auto& r : v) fps.push_back(c.frames / r.seconds);
    c.fps = median(fps);
    return c;
  };
  std::vector<double> fps, base_fps;
  CaseResult now = summarise(runs, fps);
  print_case(label, now, fps, target);
  if (!o.baseline) return;
  CaseResult before = summarise(base_runs, base_fps);
  print_case(label + " baseline", before, base_fps, 0);
  std::printf("  %-14s ratio %.2fx (median frames/s over the baseline's, same run)\n", "", now.fps / before.fps);
}

void run_bench_replay(const BenchRenderOptions& o, int w, int h) {
  namespace fs = std::filesystem;
  render::RenderOptions ro = frame_options(w, h, o.every, o.fps);
  ro.encode_threads = o.threads;
  if (o.png_level >= 0) ro.png.zlib_level = o.png_level;
  if (!o.preset.empty()) ro.x264_preset = o.preset;
  std::printf("bench render --replay %s: %dx%d, every %d, start to last byte written\n", o.replay.c_str(), w, h,
              o.every);
  if (!o.out.empty() || !o.video.empty()) {
    ro.frames_dir = o.out;
    ro.video_path = o.video;
    bench_replay_case(o.out.empty() ? "video" : o.video.empty() ? "png" : "both", o, ro,
                      o.out.empty() ? 60 : o.video.empty() ? 40 : 0);
    return;
  }
  const bool have_ffmpeg = !render::find_on_path("ffmpeg").empty();
  fs::path scratch = fs::temp_directory_path() / ("skyisle-bench-render-" + std::to_string(::getpid()));
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{scratch};
  ro.frames_dir = (scratch / "frames").string();
  bench_replay_case("png", o, ro, 40);
  if (!have_ffmpeg) {
    std::printf("  video: skipped (ffmpeg not on PATH)\n");
    return;
  }
  ro.frames_dir.clear();
  ro.video_path = (scratch / "video.mp4").string();
  bench_replay_case("video", o, ro, 60);
  ro.frames_dir = (scratch / "frames").string();
  bench_replay_case("both", o, ro, 0);
}

sim::Scenario builtin_7v7() {
  sim::Scenario s;
  s.name = "bench_render_7v7";
  sim::Island isl;
  isl.quasi = 0.2;
  isl.quasi_seed = 11;
  isl.objective = true;
  s.islands.push_back(isl);
  return s;
}

void run_bench_render(BenchRenderOptions o) {
  const auto [w, h] = size_arg_or_throw(o.size);
  if (o.frames < 1) throw CliError("--frames: must be >= 1");
  if (o.repeat == 0) o.repeat = o.replay.empty() ? 5 : 3;
  if (o.repeat < 1) throw CliError("--repeat: must be >= 1");
  if (!o.replay.empty()) return run_bench_replay(o, w, h);
  sim::Scenario s = o.scenario.empty() ? builtin_7v7() : load_scenario_or_throw(o.scenario);
  s.max_steps = 1000000;  // the largest valid (sim/scenario/scenario_fields.cpp): never a truncation mid-bench
  sim::Arena arena(s);
  arena.reset(1);
  auto red = sim::make_policy("rule"), blue = sim::make_policy("rule");
  red->reset(arena, 0, 2);
  blue->reset(arena, 1, 3);
  std::vector<sim::UavAction> a(size_t(arena.num_uavs()));
  std::span<sim::UavAction> all(a);
  const size_t nr = size_t(arena.team_size(0));
  auto step = [&] {
    if (arena.state().done()) arena.reset(arena.episode_seed() + 1);
    red->act(arena, 0, all.first(nr));
    blue->act(arena, 1, all.subspan(nr));
    arena.step(a);
  };
  render::FrameRenderer fr(s);
  render::Camera cam = fr.scene().default_camera(w, h);
  render::Image img;
  for (int i = 0; i < o.warmup_steps; ++i) {
    step();
    fr.scene().observe(render::view_of(arena.state()));
  }
  fr.render(render::view_of(arena.state()), cam, img);  // warm caches and buffers
  std::vector<double> fps;
  size_t triangles = 0;
  for (int r = 0; r < o.repeat; ++r) {
    double seconds = 0;
    for (int f = 0; f < o.frames; ++f) {
      step();
      auto t0 = std::chrono::steady_clock::now();
      render::FrameView v = render::view_of(arena.state());
      fr.scene().observe(v);
      fr.render(v, cam, img);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      triangles = std::max(triangles, fr.draw_list().triangle_count());
    }
    fps.push_back(o.frames / seconds);
  }
  std::vector<double> sorted = fps;
  std::sort(sorted.begin(), sorted.end());
  const double median_fps = median(fps);
  std::printf("bench render: %dx%d, %s, %d x %d frames (build + draw + readback), up to %zu triangles/frame\n", w, h,
              s.name.c_str(), o.repeat, o.frames, triangles);
  std::printf("  frames/s: median %.1f (min %.1f, max %.1f); target >= 60 at 1280x720: %s\n", median_fps,
              sorted.front(), sorted.back(), median_fps >= 60 ? "met" : "NOT met");
}

}  // namespace

void add_bench_render_command(CLI::App& bench, CommandResult& result) {
  (void)result;
  auto o = std::make_shared<BenchRenderOptions>();
  CLI::App* c = bench.add_subcommand("render", "Off-screen arena frames/s (OSMesa, build + draw + readback)");
  c->footer("Example: skyisle bench render --size 1280x720; skyisle bench render --replay battle.skyrep --baseline");
  c->add_option("--size", o->size, "Frame size WxH")->capture_default_str();
  c->add_option("--frames", o->frames, "Frames per repeat")->capture_default_str();
  c->add_option("--repeat", o->repeat, "Repeats; the median is reported (default 5; 3 with --replay)");
  c->add_option("--scenario", o->scenario, "Scenario JSON (default: a built-in 7 v 7)");
  c->add_option("--replay", o->replay,
                "End to end: time `render REPLAY` (PNG frames, video, both) from start to the last byte written");
  c->add_option("--out", o->out, "With --replay: frames folder (default: PNG, video and both in a scratch folder)");
  c->add_option("--video", o->video, "With --replay: OUT.mp4 or OUT.gif");
  c->add_option("--every", o->every, "With --replay: draw every K-th frame")->capture_default_str();
  c->add_option("--fps", o->fps, "With --replay: video frame rate")->capture_default_str();
  c->add_flag("--baseline", o->baseline,
              "With --replay: also time the first `render` path (GL thread only, stb PNG, RGBA pipe, x264 veryfast) and the ratio");
  c->add_option("--threads", o->threads, "With --replay: encoder threads (-1: one per core, 0: GL thread only)")
      ->capture_default_str();
  c->add_option("--png-level", o->png_level, "With --replay: zlib level 0..9 (default: the renderer's)");
  c->add_option("--preset", o->preset, "With --replay: x264 preset (default: the renderer's)");
  c->callback([o] { run_bench_render(*o); });
}

}  // namespace skyisle::app
