// app/cmd_bench.cpp — `skyisle bench` (parent) and `skyisle bench sim`: env steps/s
// of VecEnv with random actions (SPEC 7, issue 2 acceptance 6), beside the cost
// of a bare Box2D step with the same number of bodies measured in the same run,
// and their ratio. Other modules add `bench train` / `bench render` to the
// parent this returns.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/scenario_arg.h"
#include "sim/box2d_baseline.h"
#include "sim/vec_env.h"

namespace skyisle::app {
namespace {

struct BenchSimOptions {
  std::string scenario;  // empty: scenarios/10v10_rectangle.json or the built-in 10 v 10
  int steps = 20000;     // steps per env per repeat
  int envs = 1;
  int threads = 0;       // 0: min(envs, 2)
  int repeat = 5;
  uint64_t seed = 1;
};

sim::Scenario builtin_10v10() {
  sim::Scenario s;
  s.name = "builtin-10v10";
  s.red.size = s.blue.size = 10;
  sim::Island isl;
  isl.shape = sim::IslandShape::Rectangle;
  isl.center = {400, 250};
  isl.size = {160, 100};
  isl.objective = true;
  s.islands.push_back(isl);
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void run_bench_sim(const BenchSimOptions& o) {
  if (o.steps < 1) throw CliError("bench sim: --steps must be >= 1, got " + std::to_string(o.steps));
  if (o.envs < 1) throw CliError("bench sim: --envs must be >= 1, got " + std::to_string(o.envs));
  if (o.repeat < 1) throw CliError("bench sim: --repeat must be >= 1, got " + std::to_string(o.repeat));
  if (o.threads < 0) throw CliError("bench sim: --threads must be >= 0, got " + std::to_string(o.threads));
  sim::Scenario s;
  std::string source = o.scenario;
  if (source.empty()) {
    for (const std::string& cand : {std::string("scenarios/10v10_rectangle.json"),
                                    std::string(SKYISLE_SOURCE_DIR) + "/scenarios/10v10_rectangle.json"})
      if (std::filesystem::exists(cand)) {
        source = cand;
        break;
      }
  }
  if (source.empty()) {
    s = builtin_10v10();
    source = "built-in 10v10";
  } else {
    s = load_scenario_or_throw(source);
  }
  const int threads = o.threads == 0 ? std::min(o.envs, 2) : std::min(o.threads, o.envs);

  sim::VecEnv env(s, o.envs, o.seed, threads);
  const int n = env.num_uavs();
  std::vector<float> obs(size_t(o.envs) * size_t(env.obs_stride()));
  std::vector<float> rewards(size_t(o.envs) * size_t(n));
  std::vector<uint8_t> term(size_t(o.envs)), trunc(size_t(o.envs));
  env.bind({obs.data(), rewards.data(), term.data(), trunc.data()});
  env.reset();
  // Random actions from the bench's own Rng, 256 frames generated up front so
  // the timing is the environment's, not the generator's.
  sim::Rng rng(sim::mix_seed(o.seed, 0xbe4c));
  const size_t frame = size_t(o.envs) * size_t(n);
  constexpr size_t kFrames = 256;
  std::vector<sim::UavAction> actions(frame * kFrames);
  const int attack_choices = std::max(s.red.size, s.blue.size) + 1;
  const int K = std::max(1, s.ew.frequencies);
  for (auto& a : actions) {
    a.roll_rate = rng.uniform(-1.0f, 1.0f);
    a.thrust = rng.uniform(-1.0f, 1.0f);
    a.radar = int16_t(rng.below(uint32_t(K + 1)));
    a.jammer = int16_t(rng.below(uint32_t(K + 2)));
    a.attack = int16_t(rng.below(uint32_t(attack_choices)));
  }

  sim::Box2dBaseline bare(n, s.map_size, o.seed);
  const int warm = std::min(o.steps, 500);
  for (int i = 0; i < warm; ++i) {
    env.step(std::span<const sim::UavAction>(actions.data() + (size_t(i) % kFrames) * frame, frame));
    bare.step();
  }
  std::vector<double> rates, bare_us, cpu_us;
  long episodes = 0;
  for (int r = 0; r < o.repeat; ++r) {
    // Process CPU time beside wall time: on a loaded machine wall time mostly
    // measures the other processes.
    const std::clock_t c0 = std::clock();
    auto t0 = Clock::now();
    for (int i = 0; i < o.steps; ++i) {
      env.step(std::span<const sim::UavAction>(actions.data() + (size_t(i) % kFrames) * frame, frame));
      for (int k = 0; k < o.envs; ++k) episodes += term[size_t(k)] | trunc[size_t(k)];
    }
    rates.push_back(double(o.steps) * o.envs / seconds_since(t0));
    cpu_us.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC * 1e6 / (double(o.steps) * o.envs));
    t0 = Clock::now();
    for (int i = 0; i < o.steps; ++i) bare.step();
    bare_us.push_back(seconds_since(t0) * 1e6 / o.steps);
  }
  const double rate = median(rates);
  const double wall_us = 1e6 / rate;
  const double per_core_us = wall_us * threads;  // cost of one env step on one core
  const double b = median(bare_us);
  std::printf("scenario        %s (%d v %d)\n", source.c_str(), s.red.size, s.blue.size);
  std::printf("envs / threads  %d / %d, %d steps per env x %d repeats, %ld episodes ended\n",
              o.envs, threads, o.steps, o.repeat, episodes);
  std::printf("env steps/s     %.0f (median; min %.0f, max %.0f)\n", rate,
              *std::min_element(rates.begin(), rates.end()),
              *std::max_element(rates.begin(), rates.end()));
  std::printf("us/env step     %.2f wall, %.2f per core (incl. observations of all %d uavs)\n",
              wall_us, per_core_us, n);
  std::printf("cpu us/env step %.2f (process CPU time, all threads; median)\n", median(cpu_us));
  std::printf("bare Box2D step %.2f us (%d bodies, sensor island, walls; same run, median)\n", b, n);
  std::printf("ratio           %.2f x bare Box2D per core (target <= ~2)\n", per_core_us / b);
}

}  // namespace

CLI::App* add_bench_command(CLI::App& app, CommandResult& result) {
  (void)result;
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (simulation; training and rendering add theirs)");
  bench->require_subcommand(1);
  auto opts = std::make_shared<BenchSimOptions>();
  CLI::App* simc = bench->add_subcommand(
      "sim", "Env steps/s with random actions, against a bare Box2D step (SPEC 7)");
  simc->add_option("--scenario", opts->scenario,
                   "Scenario JSON (default scenarios/10v10_rectangle.json, else a built-in 10v10)");
  simc->add_option("--steps", opts->steps, "Steps per env per repeat")->capture_default_str();
  simc->add_option("--envs", opts->envs, "Environments stepped together (VecEnv)")->capture_default_str();
  simc->add_option("--threads", opts->threads, "Worker threads (0: min(envs, 2))")->capture_default_str();
  simc->add_option("--repeat", opts->repeat, "Repeats; the median is reported")->capture_default_str();
  simc->add_option("--seed", opts->seed, "Seed of envs and actions")->capture_default_str();
  simc->callback([opts] { run_bench_sim(*opts); });
  return bench;
}

}  // namespace skyisle::app
