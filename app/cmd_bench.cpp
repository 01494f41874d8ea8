// app/cmd_bench.cpp — `skyisle bench` (parent) and `skyisle bench sim`: env steps/s
// of VecEnv with random actions, beside the bound of independent single-env
// threads and the cost of a bare Box2D step with the same number of bodies,
// all measured in the same run (README "Performance"). Other modules add
// `bench train` / `bench render` to the parent this returns.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "app/scenario_arg.h"
#include "app/statistics.h"
#include "sim/world/box2d_baseline.h"
#include "sim/scenario/scenario.h"
#include "sim/world/vec_env.h"

namespace skyisle::app {
namespace {

struct BenchSimOptions {
  std::string scenario;  // empty: scenarios/10v10_rectangle.json or the built-in 10 v 10
  int steps = 20000;     // steps per env per repeat
  int envs = 0;          // 0: one env per thread
  int threads = 0;       // 0: min(envs, 2), or 2 when --envs is not given
  int batch = 64;        // steps per hand-off to the workers (1: VecEnv::step every step)
  int repeat = 5;
  uint64_t seed = 1;
  bool sweep = false;
};

sim::Scenario builtin_10v10() { return sim::one_island_scenario("builtin-10v10", 10); }

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Random actions from the bench's own Rng, kFrames frames per env generated up
// front so the timing is the environment's, not the generator's.
constexpr size_t kFrames = 256;
std::vector<sim::UavAction> random_actions(const sim::Scenario& s, int uavs, uint64_t seed) {
  sim::Rng rng(sim::mix_seed(seed, 0xbe4c));
  std::vector<sim::UavAction> actions(size_t(uavs) * kFrames);
  sim::ActionLayout layout;
  layout.attack_choices = std::max(s.red.size, s.blue.size) + 1;
  const int K = std::max(1, s.ew.frequencies);
  layout.radar_choices = K + 1;
  layout.jammer_choices = K + 2;
  for (auto& a : actions) a = sim::random_uav_action(rng, layout);
  return actions;
}

struct alignas(64) EpisodeCount {
  long n = 0;
};

// One VecEnv configuration: `envs` envs on `threads` workers, random actions
// (each env reads its own frame sequence), observations of every uav written.
class VecEnvRun {
 public:
  VecEnvRun(const sim::Scenario& s, int envs, int threads, int batch, uint64_t seed)
      : env_(s, envs, seed, threads), batch_(batch), count_(size_t(envs)) {
    n_ = env_.num_uavs();
    obs_.assign(size_t(envs) * size_t(env_.obs_stride()), 0.0f);
    rewards_.assign(size_t(envs) * size_t(n_), 0.0f);
    term_.assign(size_t(envs), 0);
    trunc_.assign(size_t(envs), 0);
    env_.bind({obs_.data(), rewards_.data(), term_.data(), trunc_.data()});
    env_.reset();
    for (int k = 0; k < envs; ++k) frames_.push_back(random_actions(s, n_, sim::mix_seed(seed, uint64_t(k))));
    step_all(std::min(500, 4 * batch_));  // warm-up
  }
  // Steps every env `steps` times; returns wall seconds.
  double step_all(int steps) {
    const auto t0 = Clock::now();
    if (batch_ <= 1) {
      std::vector<sim::UavAction>& frame = frame_scratch();
      for (int i = 0; i < steps; ++i) {
        for (int k = 0; k < env_.num_envs(); ++k) {
          const sim::UavAction* src = frames_[size_t(k)].data() + ((t_ + size_t(i)) % kFrames) * size_t(n_);
          std::copy(src, src + n_, frame.begin() + ptrdiff_t(k) * n_);
        }
        env_.step(frame);
        for (int k = 0; k < env_.num_envs(); ++k) count_[size_t(k)].n += term_[size_t(k)] | trunc_[size_t(k)];
      }
    } else {
      for (int done = 0; done < steps; done += batch_) {
        const int b = std::min(batch_, steps - done);
        const size_t t = t_ + size_t(done);
        env_.run_steps(
            b,
            [&](int k, int i, std::span<sim::UavAction> out) {
              const sim::UavAction* src = frames_[size_t(k)].data() + ((t + size_t(i)) % kFrames) * size_t(n_);
              std::copy(src, src + n_, out.begin());
            },
            [&](int k, int) { count_[size_t(k)].n += term_[size_t(k)] | trunc_[size_t(k)]; });
      }
    }
    t_ += size_t(steps);
    return seconds_since(t0);
  }
  long episodes() const {
    long n = 0;
    for (const auto& c : count_) n += c.n;
    return n;
  }
  int threads() const { return env_.threads(); }

 private:
  std::vector<sim::UavAction>& frame_scratch() {
    if (frame_.empty()) frame_.resize(size_t(env_.num_envs()) * size_t(n_));
    return frame_;
  }
  sim::VecEnv env_;
  int batch_ = 1, n_ = 0;
  size_t t_ = 0;
  std::vector<float> obs_, rewards_;
  std::vector<uint8_t> term_, trunc_;
  std::vector<std::vector<sim::UavAction>> frames_;
  std::vector<sim::UavAction> frame_;
  std::vector<EpisodeCount> count_;
};

// The bound: `workers` threads, each with its own single Arena, no pool and no
// synchronisation, started together; returns total env steps/s.
double independent_workers(const sim::Scenario& s, int workers, int steps, uint64_t seed) {
  std::vector<double> secs(size_t(workers), 0.0);
  auto work = [&](int w) {
    sim::Arena a(s);
    a.reset(sim::mix_seed(seed, uint64_t(w)));
    const int n = a.num_uavs();
    const auto frames = random_actions(s, n, sim::mix_seed(seed, uint64_t(w)));
    std::vector<float> obs(size_t(a.obs_size(0, 0)) * size_t(n) + 256);
    uint64_t episode = 0;
    auto run = [&](int count, size_t t0) {
      for (int i = 0; i < count; ++i) {
        a.step(std::span<const sim::UavAction>(frames.data() + ((t0 + size_t(i)) % kFrames) * size_t(n), size_t(n)));
        if (a.state().done()) a.reset(sim::mix_seed(sim::mix_seed(seed, uint64_t(w)), ++episode));
        float* o = obs.data();
        for (int t = 0; t < 2; ++t)
          for (int u = 0; u < a.team_size(t); ++u) {
            a.observe(t, u, o);
            o += a.obs_size(t, u);
          }
      }
    };
    run(500, 0);
    const auto t0 = Clock::now();
    run(steps, 500);
    secs[size_t(w)] = seconds_since(t0);
  };
  std::vector<std::thread> ts;
  for (int w = 1; w < workers; ++w) ts.emplace_back(work, w);
  work(0);
  for (auto& t : ts) t.join();
  return double(steps) * workers / *std::max_element(secs.begin(), secs.end());
}

sim::Scenario bench_scenario(const BenchSimOptions& o, std::string* source) {
  *source = o.scenario;
  if (source->empty()) {
    for (const std::string& cand : {std::string("scenarios/10v10_rectangle.json"),
                                    std::string(SKYISLE_SOURCE_DIR) + "/scenarios/10v10_rectangle.json"})
      if (std::filesystem::exists(cand)) {
        *source = cand;
        break;
      }
  }
  if (source->empty()) {
    *source = "built-in 10v10";
    return builtin_10v10();
  }
  return load_scenario_or_throw(*source);
}

// --sweep: every configuration below measured in the same run, repeats
// interleaved (config A, B, ..., then again) so load changes hit all alike.
void run_bench_sweep(const BenchSimOptions& o, const sim::Scenario& s, const std::string& source) {
  struct Config {
    const char* what;
    int envs, threads, batch;  // envs 0: the independent-workers bound
    std::unique_ptr<VecEnvRun> run;
    std::vector<double> rates, cpu_us;
  };
  std::vector<Config> cs;
  cs.push_back({"bound: 2 independent single-env threads", 0, 2, 0, nullptr, {}, {}});
  cs.push_back({"bound: 1 single-env thread", 0, 1, 0, nullptr, {}, {}});
  for (int envs : {1, 2, 4, 8})
    for (int threads : {1, 2}) {
      if (threads > envs) continue;
      cs.push_back({"VecEnv::run_steps", envs, threads, o.batch, nullptr, {}, {}});
    }
  for (int envs : {2, 8}) cs.push_back({"VecEnv::step (hand-off every step)", envs, 2, 1, nullptr, {}, {}});
  for (auto& c : cs)
    if (c.envs > 0) c.run = std::make_unique<VecEnvRun>(s, c.envs, c.threads, c.batch, o.seed);
  for (int r = 0; r < o.repeat; ++r)
    for (auto& c : cs) {
      const std::clock_t c0 = std::clock();
      double rate = 0;
      long env_steps = 0;
      if (c.envs == 0) {
        rate = independent_workers(s, c.threads, o.steps, o.seed + uint64_t(r));
        env_steps = long(o.steps) * c.threads;
      } else {
        // Same work per repeat for every config: o.steps env steps per thread.
        const int steps = std::max(1, o.steps * c.threads / c.envs);
        rate = double(steps) * c.envs / c.run->step_all(steps);
        env_steps = long(steps) * c.envs;
      }
      c.rates.push_back(rate);
      c.cpu_us.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC * 1e6 / double(env_steps));
    }
  std::printf("scenario  %s (%d v %d), %d env steps per thread per repeat, %d repeats, medians\n",
              source.c_str(), s.red.size, s.blue.size, o.steps, o.repeat);
  std::printf("%-42s %5s %7s %5s %12s %12s %9s\n", "driver", "envs", "threads", "batch", "env steps/s",
              "cpu us/step", "of bound");
  const double bound2 = median(cs[0].rates);
  for (const auto& c : cs) {
    const double m = median(c.rates);
    std::printf("%-42s %5d %7d %5d %12.0f %12.2f %8.0f%%\n", c.what, c.envs == 0 ? c.threads : c.envs,
                c.threads, c.envs == 0 ? 0 : c.batch, m, median(c.cpu_us), 100.0 * m / bound2);
  }
}

void run_bench_sim(const BenchSimOptions& o) {
  if (o.steps < 1) throw CliError("bench sim: --steps must be >= 1, got " + std::to_string(o.steps));
  if (o.envs < 0) throw CliError("bench sim: --envs must be >= 1 (0: one per thread), got " + std::to_string(o.envs));
  if (o.repeat < 1) throw CliError("bench sim: --repeat must be >= 1, got " + std::to_string(o.repeat));
  if (o.threads < 0) throw CliError("bench sim: --threads must be >= 0, got " + std::to_string(o.threads));
  if (o.batch < 1) throw CliError("bench sim: --batch must be >= 1, got " + std::to_string(o.batch));
  std::string source;
  const sim::Scenario s = bench_scenario(o, &source);
  if (o.sweep) {
    run_bench_sweep(o, s, source);
    return;
  }
  const int threads0 = o.threads == 0 ? (o.envs == 0 ? 2 : std::min(o.envs, 2)) : o.threads;
  const int envs = o.envs == 0 ? threads0 : o.envs;
  const int threads = std::min(threads0, envs);

  VecEnvRun env(s, envs, threads, o.batch, o.seed);
  const int n = s.red.size + s.blue.size;
  sim::Box2dBaseline bare(n, s.map_size, o.seed);
  for (int i = 0; i < std::min(o.steps, 500); ++i) bare.step();
  std::vector<double> rates, bare_us, cpu_us, bound;
  for (int r = 0; r < o.repeat; ++r) {
    // Process CPU time beside wall time: on a loaded machine wall time mostly
    // measures the other processes.
    const std::clock_t c0 = std::clock();
    rates.push_back(double(o.steps) * envs / env.step_all(o.steps));
    cpu_us.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC * 1e6 / (double(o.steps) * envs));
    auto t0 = Clock::now();
    for (int i = 0; i < o.steps; ++i) bare.step();
    bare_us.push_back(seconds_since(t0) * 1e6 / o.steps);
    bound.push_back(independent_workers(s, threads, o.steps, o.seed + uint64_t(r)));
  }
  const double rate = median(rates);
  const double wall_us = 1e6 / rate;
  const double per_core_us = wall_us * threads;  // cost of one env step on one core
  const double b = median(bare_us);
  std::printf("scenario        %s (%d v %d)\n", source.c_str(), s.red.size, s.blue.size);
  std::printf("envs / threads  %d / %d, batch %d, %d steps per env x %d repeats, %ld episodes ended\n",
              envs, threads, o.batch, o.steps, o.repeat, env.episodes());
  std::printf("env steps/s     %.0f (median; min %.0f, max %.0f)\n", rate,
              *std::min_element(rates.begin(), rates.end()),
              *std::max_element(rates.begin(), rates.end()));
  std::printf("us/env step     %.2f wall, %.2f per core (incl. observations of all %d uavs)\n",
              wall_us, per_core_us, n);
  std::printf("cpu us/env step %.2f (process CPU time, all threads; median)\n", median(cpu_us));
  std::printf("bound           %.0f env steps/s (%d independent single-env threads, same run, median); %.0f%%\n",
              median(bound), threads, 100.0 * rate / median(bound));
  std::printf("bare Box2D step %.2f us (%d bodies, sensor island, walls; same run, median)\n", b, n);
  std::printf("ratio           %.2f x bare Box2D per core (target <= ~2)\n", per_core_us / b);
}

}  // namespace

CLI::App* add_bench_command(CLI::App& app, CommandResult& result) {
  (void)result;
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (simulation; training and rendering add theirs)");
  bench->footer("Example: skyisle bench sim --threads 2   (README \"Performance\")");
  bench->require_subcommand(1);
  auto opts = std::make_shared<BenchSimOptions>();
  CLI::App* simc = bench->add_subcommand(
      "sim", "Env steps/s with random actions, against independent threads and a bare Box2D step");
  simc->footer("Example: skyisle bench sim --threads 2 --repeat 5; skyisle bench sim --sweep");
  simc->add_option("--scenario", opts->scenario,
                   "Scenario JSON (default scenarios/10v10_rectangle.json, else a built-in 10v10)");
  simc->add_option("--steps", opts->steps, "Steps per env per repeat")->capture_default_str();
  simc->add_option("--envs", opts->envs, "Environments stepped together (VecEnv; 0: one per thread)")
      ->capture_default_str();
  simc->add_option("--threads", opts->threads, "Worker threads (0: min(envs, 2), 2 without --envs)")
      ->capture_default_str();
  simc->add_option("--batch", opts->batch,
                   "Steps per hand-off to the workers (VecEnv::run_steps); 1: VecEnv::step every step")
      ->capture_default_str();
  simc->add_flag("--sweep", opts->sweep,
                 "Measure 1/2/4/8 envs on 1 and 2 threads, per-step hand-off, and the bound of "
                 "independent single-env threads, all in one run");
  simc->add_option("--repeat", opts->repeat, "Repeats; the median is reported")->capture_default_str();
  simc->add_option("--seed", opts->seed, "Seed of envs and actions")->capture_default_str();
  simc->callback([opts] { run_bench_sim(*opts); });
  return bench;
}

}  // namespace skyisle::app
