// app/cmd_bench_render.cpp — `skyisle bench render [--size WxH] [--frames N]
// [--repeat R]`: arena frames/s through the whole off-screen path (scene build,
// one VBO upload, draw, readback into an Image), SPEC 7 target >= 60 frames/s at
// 1280x720 on llvmpipe. The battle advances between frames (rule vs rule) but
// the simulation step is not timed. Median over repeats.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/scenario_arg.h"
#include "render/frame_renderer.h"
#include "sim/arena.h"
#include "sim/policy.h"

namespace skyisle::app {
namespace {

struct BenchRenderOptions {
  std::string size = "1280x720", scenario;
  int frames = 300, repeat = 5, warmup_steps = 60;
};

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

void run_bench_render(const BenchRenderOptions& o) {
  int w = 0, h = 0;
  try {
    render::parse_size(o.size, "--size", &w, &h);
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what());
  }
  if (o.frames < 1) throw CliError("--frames: must be >= 1");
  if (o.repeat < 1) throw CliError("--repeat: must be >= 1");
  sim::Scenario s = o.scenario.empty() ? builtin_7v7() : load_scenario_or_throw(o.scenario);
  s.max_steps = 1 << 30;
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
  double median = sorted[sorted.size() / 2];
  if (sorted.size() % 2 == 0) median = 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  std::printf("bench render: %dx%d, %s, %d x %d frames (build + draw + readback), up to %zu triangles/frame\n", w, h,
              s.name.c_str(), o.repeat, o.frames, triangles);
  std::printf("  frames/s: median %.1f (min %.1f, max %.1f); target >= 60 at 1280x720 (SPEC 7): %s\n", median,
              sorted.front(), sorted.back(), median >= 60 ? "met" : "NOT met");
}

}  // namespace

void add_bench_render_command(CLI::App& bench, CommandResult& result) {
  (void)result;
  auto o = std::make_shared<BenchRenderOptions>();
  CLI::App* c = bench.add_subcommand("render", "Off-screen arena frames/s (OSMesa, build + draw + readback)");
  c->add_option("--size", o->size, "Frame size WxH")->capture_default_str();
  c->add_option("--frames", o->frames, "Frames per repeat")->capture_default_str();
  c->add_option("--repeat", o->repeat, "Repeats; the median is reported")->capture_default_str();
  c->add_option("--scenario", o->scenario, "Scenario JSON (default: a built-in 7 v 7)");
  c->callback([o] { run_bench_render(*o); });
}

}  // namespace skyisle::app
