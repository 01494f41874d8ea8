// app/cmd_bench_train.cpp — `skyisle bench train`: the training figures of SPEC 7:
// gradient updates/s at a batch size (one update = every agent's critic and actor
// step, PER sampling and priority write-back included), env steps/s of rollouts
// with the actors acting, the projection for the paper's budget (100 episodes x
// 13,000 steps, one update round every train_every steps), and the peak RSS with
// a full-size replay buffer allocated (VmHWM from /proc/self/status).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/scenario_arg.h"
#include "rl/actor_policy.h"
#include "rl/maddpg.h"
#include "rl/prioritized_replay.h"
#include "rl/worker_pool.h"
#include "sim/arena.h"
#include "sim/policy.h"

namespace skyisle::app {
namespace {

struct BenchTrainArgs {
  int agents = 7, batch = 256, repeats = 5, threads = 2, updates = 40, train_every = 100;
  long long buffer = 500000;
  std::string scenario;
};

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void run_bench_train(const BenchTrainArgs& a) {
  std::string path = a.scenario.empty() ? std::string(SKYISLE_SOURCE_DIR) + "/scenarios/" + std::to_string(a.agents) +
                                              "v" + std::to_string(a.agents) + "_rectangle.json"
                                        : a.scenario;
  sim::Scenario s = load_scenario_or_throw(path);
  if (a.batch < 1 || a.repeats < 1 || a.updates < 1 || a.buffer < a.batch)
    throw CliError("bench train: --batch, --repeats, --updates must be >= 1 and --buffer >= --batch", 2);
  sim::Arena arena(s);
  rl::TeamSpec spec = rl::make_team_spec(arena, 0);
  rl::WorkerPool pool(a.threads);
  rl::MaddpgConfig mc;
  mc.max_batch = a.batch;
  rl::Maddpg m(spec.agents, mc, &pool);
  rl::ReplayConfig rc;
  rc.capacity = size_t(a.buffer);
  rc.agents = spec.agents;
  rl::PrioritizedReplay replay(rc);
  std::printf("bench train: %s (%d v %d), %d learning agents, critic input %d, batch %d, buffer %lld, %d threads\n",
              s.name.c_str(), s.red.size, s.blue.size, m.num_agents(), m.critic_input(), a.batch, a.buffer,
              a.threads);

  // Rollouts: the actors act for red (deterministic heads are as costly as
  // exploratory ones), rule for blue; every transition is stored in the replay.
  std::string dims_o, dims_a;
  for (const auto& ag : spec.agents) {
    dims_o += (dims_o.empty() ? "" : ",") + std::to_string(ag.obs_dim);
    dims_a += (dims_a.empty() ? "" : ",") + std::to_string(ag.action_dim());
  }
  // The same shapes for the PyTorch peer (bench/peer/maddpg_update_torch.py).
  std::printf("  --obs-dims %s --act-dims %s\n", dims_o.c_str(), dims_a.c_str());
  rl::ActorPolicy red(m, spec);
  auto blue = sim::make_policy("rule");
  std::vector<sim::UavAction> actions(size_t(arena.num_uavs()));
  std::vector<float> obs(size_t(m.total_obs())), fin(size_t(m.total_obs())), act(size_t(m.total_act())), rew(size_t(m.num_agents()));
  const size_t NR = size_t(arena.team_size(0));
  std::vector<double> step_rates;
  uint64_t ep = 0;
  arena.reset(ep);
  blue->reset(arena, 1, ep);
  for (int r = 0; r < a.repeats; ++r) {
    const int steps = 2000;
    auto t0 = std::chrono::steady_clock::now();
    for (int t = 0; t < steps; ++t) {
      for (int u = 0; u < m.num_agents(); ++u) arena.observe(0, u, obs.data() + m.obs_offset(u));
      std::span<sim::UavAction> all(actions);
      red.act(arena, 0, all.subspan(0, NR));
      blue->act(arena, 1, all.subspan(NR));
      for (int u = 0; u < m.num_agents(); ++u)
        rl::from_uav_action(spec.heads[size_t(u)], actions[size_t(u)], act.data() + m.act_offset(u));
      arena.step(actions);
      for (int u = 0; u < m.num_agents(); ++u) rew[size_t(u)] = arena.state().reward[size_t(u)];
      const bool done = arena.state().done();
      if (done)
        for (int u = 0; u < m.num_agents(); ++u) arena.observe(0, u, fin.data() + m.obs_offset(u));
      replay.add(0, obs.data(), act.data(), rew.data(), arena.state().terminated,
                 arena.state().truncated && !arena.state().terminated, done ? fin.data() : nullptr);
      if (done) {
        arena.reset(++ep);
        blue->reset(arena, 1, ep);
      }
    }
    step_rates.push_back(steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  // Updates: sample (PER, n = 3), update every agent, write priorities back.
  rl::ReplayBatchStorage batch(a.batch, replay.total_obs(), replay.total_act(), m.num_agents());
  rl::ReplayBatch view = batch.view();
  std::vector<float> prio(size_t(a.batch));
  sim::Rng rng(1);
  std::vector<double> upd_rates;
  for (int r = 0; r < a.repeats + 1; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int u = 0; u < a.updates; ++u) {
      replay.sample(a.batch, 0.4, rng, view);
      rl::MaddpgBatch mb{a.batch, view.obs, view.actions, view.returns, view.next_obs, view.discount, view.weights};
      m.update(mb, prio.data());
      replay.update_priorities(view.indices, prio.data(), a.batch);
    }
    double rate = a.updates / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) upd_rates.push_back(rate);  // the first repeat warms caches and pages
  }
  const double ups = median(upd_rates), sps = median(step_rates);
  const double budget_steps = 100.0 * 13000.0;
  const double projected = budget_steps / sps + budget_steps / a.train_every / ups;
  std::printf("  gradient updates/s (batch %d): %.1f  (median of %d repeats of %d updates)\n", a.batch, ups,
              a.repeats, a.updates);
  std::printf("  agent-updates/s:               %.1f\n", ups * m.num_agents());
  std::printf("  env steps/s with actors acting: %.0f (median of %d repeats)\n", sps, a.repeats);
  std::printf("  paper budget 100 x 13000 steps, one update every %d steps: %.1f min projected\n", a.train_every,
              projected / 60.0);
  std::printf("  replay memory %.1f MB, peak RSS %.1f MB\n", replay.memory_bytes() / 1048576.0, peak_rss_mb());
}

}  // namespace

void add_bench_train_command(CLI::App& bench, CommandResult&) {
  auto a = std::make_shared<BenchTrainArgs>();
  CLI::App* c = bench.add_subcommand("train", "MADDPG update throughput, rollout speed, memory (SPEC 7)");
  c->add_option("--agents", a->agents, "Team size N of the N v N rectangle scenario (default 7)");
  c->add_option("--batch", a->batch, "Batch size (default 256)");
  c->add_option("--scenario", a->scenario, "Scenario file instead of --agents");
  c->add_option("--repeats", a->repeats, "Repeats for the medians (default 5)");
  c->add_option("--updates", a->updates, "Updates per repeat (default 40)");
  c->add_option("--threads", a->threads, "Worker threads (default 2)");
  c->add_option("--buffer", a->buffer, "Replay capacity allocated (default 5e5)");
  c->add_option("--train-every", a->train_every, "Env steps per update round for the projection (default 100)");
  c->callback([a] { run_bench_train(*a); });
}

}  // namespace skyisle::app
