// tests/render/make_render_fixtures.cpp — writes the replay fixtures the render
// snapshot tests draw (tests/data/replays/render_*.skyrep). Goldens come from
// these committed files, not from live simulations, so sim changes do not move
// them. Regenerate (then SKYISLE_UPDATE_GOLDENS=1 the snapshot tests) with:
//   build/tests/render/render_fixture_gen scenarios tests/data/replays
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "sim/world/arena.h"
#include "sim/policy/policy.h"
#include "sim/recording/recording.h"
#include "sim/scenario/scenario.h"

using namespace skyisle::sim;

namespace {

Scenario load(const std::string& path) {
  ScenarioLoad l = load_scenario_file(path);
  if (!l.scenario) {
    for (const auto& p : l.problems) std::fprintf(stderr, "%s\n", format_problem(path, p).c_str());
    throw std::runtime_error(path + ": does not load");
  }
  return *l.scenario;
}

// Rule vs rule 7 v 7 for a few hundred steps: contact, shots, jamming, kills.
void battle(const std::string& scenarios, const std::string& out) {
  Scenario s = load(scenarios + "/7v7_ellipse.json");
  s.max_steps = 140;
  Arena arena(s);
  arena.reset(7);
  auto red = make_policy("rule"), blue = make_policy("rule");
  red->reset(arena, 0, 101);
  blue->reset(arena, 1, 202);
  std::vector<UavAction> a(size_t(arena.num_uavs()));
  std::span<UavAction> all(a);
  RecordingWriter w;
  w.open(out, arena, "rule", "rule");
  while (!arena.state().done()) {
    red->act(arena, 0, all.first(size_t(arena.team_size(0))));
    blue->act(arena, 1, all.subspan(size_t(arena.team_size(0))));
    arena.step(a);
    w.add_step(arena, a);
  }
  w.finish(arena);
}

// Red circles the objective while blue holds a racetrack far to the east: an
// uncontested capture in progress (Arena::place_uav scripts both sides).
void capture(const std::string& scenarios, const std::string& out) {
  Scenario s = load(scenarios + "/7v7_rectangle.json");
  s.max_steps = 90;
  Arena arena(s);
  arena.reset(3);
  Vec2 c = s.islands[size_t(s.objective_index())].center;
  std::vector<UavAction> a(size_t(arena.num_uavs()));
  std::span<UavAction> all(a);
  RecordingWriter w;
  auto place_red = [&](int step) {
    for (int i = 0; i < arena.team_size(0); ++i) {
      double ang = 2 * kPi * i / arena.team_size(0) + 0.03 * step;
      double r = 20 + 8 * (i % 3);
      arena.place_uav(0, i, {c.x + r * std::cos(ang), c.y + 0.6 * r * std::sin(ang)}, ang + kPi / 2, 3.0);
    }
    for (int i = 0; i < arena.team_size(1); ++i)
      arena.place_uav(1, i, {700.0 - 12 * (i % 2), 130.0 + 40 * i + 1.5 * (step % 20)}, kPi / 2, 3.0);
  };
  place_red(0);
  w.open(out, arena, "scripted", "scripted");
  for (int step = 1; !arena.state().done(); ++step) {
    for (auto& x : all.first(size_t(arena.team_size(0)))) x = UavAction{0, 0, 1, 0, 0};
    for (auto& x : all.subspan(size_t(arena.team_size(0)))) x = UavAction{0, 0, 2, 0, 0};
    arena.step(a);
    w.add_step(arena, a);
    place_red(step);
  }
  w.finish(arena);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENARIO_DIR OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    std::string sc = argv[1], out = argv[2];
    battle(sc, out + "/render_battle_7v7.skyrep");
    capture(sc, out + "/render_capture_7v7.skyrep");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_fixture_gen: %s\n", e.what());
    return 1;
  }
  std::printf("wrote %s/render_battle_7v7.skyrep and render_capture_7v7.skyrep\n", argv[2]);
  return 0;
}
