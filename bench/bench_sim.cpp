// bench/bench_sim.cpp — the simulation against its floor (README "Performance":
// an env step should cost at most about twice a bare Box2D step): a bare Box2D
// 2.4.1 b2World::Step with the same number of moving circle bodies, one sensor
// island and map walls at our scale (sim/world/box2d_baseline.h), versus a full
// Arena::step with random actions (physics, sensing, EW, combat, capture,
// rewards) plus every unit's observation, at 10 v 10 and 50 v 50, and VecEnv on
// 1 or 2 threads.
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true.
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/world/arena.h"
#include "sim/world/box2d_baseline.h"
#include "sim/scenario/scenario.h"
#include "sim/world/vec_env.h"

namespace {

using namespace skyisle::sim;

Scenario bench_scenario(int per_side) { return one_island_scenario("bench", per_side); }

// 256 frames of random actions, generated once so the timed loop measures the env.
std::vector<UavAction> random_frames(int uavs, int attack_choices, uint64_t seed) {
  Rng r(seed);
  std::vector<UavAction> v(size_t(uavs) * 256);
  ActionLayout layout;  // K = 10 frequency points
  layout.attack_choices = attack_choices;
  for (auto& a : v) a = random_uav_action(r, layout);
  return v;
}

void BM_Box2dBareStep(benchmark::State& st) {
  Box2dBaseline b(int(st.range(0)), {800, 500}, 1);
  for (int i = 0; i < 100; ++i) b.step();
  for (auto _ : st) b.step();
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Box2dBareStep)->Arg(20)->Arg(100);

void BM_ArenaStep(benchmark::State& st) {
  const int n = int(st.range(0));
  Arena a(bench_scenario(n));
  a.reset(1);
  const auto frames = random_frames(a.num_uavs(), n + 1, 2);
  std::vector<float> obs(size_t(a.obs_size(0, 0)) + 64);
  uint64_t episode = 0;
  size_t f = 0;
  for (auto _ : st) {
    a.step(std::span<const UavAction>(frames.data() + f * size_t(a.num_uavs()), size_t(a.num_uavs())));
    f = (f + 1) & 255;
    for (int t = 0; t < 2; ++t)
      for (int u = 0; u < a.team_size(t); ++u) a.observe(t, u, obs.data());
    if (a.state().done()) a.reset(++episode);
    benchmark::DoNotOptimize(obs.data());
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ArenaStep)->Arg(10)->Arg(50);

void BM_VecEnvStep(benchmark::State& st) {
  const int envs = int(st.range(0)), threads = int(st.range(1));
  VecEnv v(bench_scenario(10), envs, 1, threads);
  std::vector<float> obs(size_t(envs) * size_t(v.obs_stride())), rew(size_t(envs * v.num_uavs()));
  std::vector<uint8_t> term(static_cast<size_t>(envs)), trunc(static_cast<size_t>(envs));
  v.bind({obs.data(), rew.data(), term.data(), trunc.data()});
  v.reset();
  const auto frames = random_frames(envs * v.num_uavs(), 11, 3);
  size_t f = 0;
  const size_t frame = size_t(envs) * size_t(v.num_uavs());
  for (auto _ : st) {
    v.step(std::span<const UavAction>(frames.data() + (f % (frames.size() / frame)) * frame, frame));
    ++f;
  }
  st.SetItemsProcessed(st.iterations() * envs);  // env steps
}
BENCHMARK(BM_VecEnvStep)->Args({1, 1})->Args({2, 2})->Args({8, 2})->UseRealTime();

}  // namespace
