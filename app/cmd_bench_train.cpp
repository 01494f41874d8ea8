// app/cmd_bench_train.cpp — `skyisle bench train`: the training figures of the README's Performance table:
// gradient updates/s at a batch size (one update = every agent's critic and actor
// step, PER sampling and priority write-back included), env steps/s of rollouts
// with the actors acting, the projection for the paper's budget (100 episodes x
// 13,000 steps, one update round every train_every steps), and the peak RSS with
// a full-size replay buffer allocated (VmHWM from /proc/self/status).
// GFLOP/s of the update = 2 x the multiply-adds of its network passes
// (rl::Maddpg::update_macs) x updates/s, beside the machine's fp32 GEMM peak
// measured in the same run: an Eigen 1024^3 SGEMM (the same kernels the update
// uses) on one thread and on every worker thread at once. --peer runs the
// PyTorch peer (bench/peer/run-peer.sh) on the same shapes right after.
// --algo mappo: env steps/s of MAPPO training rounds (rollouts with the policy
// acting, then GAE and the PPO epochs: rl/training_rounds.h, the rounds `train`
// plays) beside rounds of rollouts alone in the same run, and their ratio.
#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/config_flags.h"
#include "app/scenario_arg.h"
#include "app/statistics.h"
#include "rl/actor_policy.h"
#include "rl/maddpg.h"
#include "rl/prioritized_replay.h"
#include "rl/trainer.h"
#include "rl/training_rounds.h"
#include "rl/worker_pool.h"
#include "sim/world/arena.h"
#include "sim/policy/policy.h"

namespace skyisle::app {
namespace {

// The flags that are training config keys (app/config_flags.h): the benchmark
// measures the update `train` would run with the same keys and defaults.
constexpr ConfigFlag kKeyFlags[] = {
    {"--batch", "batch_size", "N", "Batch size (default 256)"},
    {"--threads", "threads", "N", "Worker threads (default 2)"},
    {"--buffer", "buffer_size", "N",
     "Replay capacity allocated (default 0: as `train` sizes it, 5e5 slots or as many as fit in 2 GiB)"},
    {"--arch", "arch", "A", "Networks: paper (per-agent MLPs) or entity (docs/training.md \"Entity networks\")"},
    {"--entity-width", "entity_width", "W", "Entity networks: slot encoder width (default 32)"},
    {"--update-agents", "update_agents", "N", "Entity networks: agents per type per update, 0 = all (default)"},
    {"--train-every", "train_every", "T", "Env steps per update round for the projection (default 100)"},
    {"--algo", "algo", "A",
     "maddpg (default: Rainbow-MADDPG updates/s) or mappo (env steps/s of MAPPO training rounds beside "
     "rollouts alone)"},
    {"--envs", "envs", "E", "MAPPO: envs stepped side by side, one episode each per round (default 8)"},
    {"--max-steps", "max_steps", "T", "MAPPO: steps per episode, the round's rollout length (default 500)"},
    {"--ppo-epochs", "ppo_epochs", "N", "MAPPO: passes over the round's rollout (default 5)"},
    {"--ppo-minibatches", "ppo_minibatches", "N", "MAPPO: minibatches per pass (default 2)"},
};

struct BenchTrainArgs {
  int agents = 7, repeats = 5, updates = 40;
  std::string scenario;
  bool peer = false;
  std::unique_ptr<ConfigFlags> flags;
};

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

// fp32 GEMM peak probe: C = A B at n x n x n with Eigen, once per worker thread
// concurrently (each worker its own matrices); returns the aggregate GFLOP/s,
// median over `repeats`.
double sgemm_probe(rl::WorkerPool& pool, int workers, int n, int repeats) {
  struct Mats {
    Eigen::MatrixXf a, b, c;
  };
  std::vector<Mats> m(static_cast<size_t>(workers));
  for (int w = 0; w < workers; ++w) {
    m[size_t(w)].a = Eigen::MatrixXf::Random(n, n);
    m[size_t(w)].b = Eigen::MatrixXf::Random(n, n);
    m[size_t(w)].c = Eigen::MatrixXf::Zero(n, n);
  }
  auto run = [&](int w) {
    if (w < workers) m[size_t(w)].c.noalias() = m[size_t(w)].a * m[size_t(w)].b;
  };
  std::vector<double> rates;
  for (int r = 0; r < repeats + 1; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    if (workers == 1) run(0);
    else pool.parallel_for(pool.size(), run);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) rates.push_back(workers * 2.0 * double(n) * n * n / s / 1e9);  // first: warm-up
  }
  return median(rates);
}

// Runs the PyTorch peer script on the same shapes; returns its updates/s (0 if it failed).
double run_peer(const std::string& dims_o, const std::string& dims_a, int batch) {
  const std::string cmd = std::string("sh '") + SKYISLE_SOURCE_DIR + "/bench/peer/run-peer.sh' --obs-dims " + dims_o +
                          " --act-dims " + dims_a + " --batch " + std::to_string(batch) + " 2>&1";
  std::printf("  peer: %s\n", cmd.c_str());
  std::fflush(stdout);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return 0;
  char line[1024];
  double best = 0;
  while (std::fgets(line, sizeof line, p)) {
    std::printf("  | %s", line);
    const char* key = std::strstr(line, "PEER_BEST_UPDATES_PER_S=");
    if (key) best = std::atof(key + std::strlen("PEER_BEST_UPDATES_PER_S="));
  }
  const int rc = pclose(p);
  return rc == 0 ? best : 0;
}

// The config keys the benchmark reads, from its flags over `cfg`, range-checked as `train` checks them.
rl::TrainConfig bench_config(const BenchTrainArgs& a, rl::TrainConfig cfg = {}) {
  try {
    a.flags->apply(cfg);
    rl::validate_config(cfg);
  } catch (const rl::ConfigError& e) {
    throw CliError(std::string("bench train: ") + e.what(), 2);
  }
  return cfg;
}

// Red's learner as the rounds call it, with its end_round() (MAPPO: GAE and the
// PPO epochs) timed, or left out for the rounds of rollouts alone.
class TimedRoundEnd final : public rl::Learner {
 public:
  explicit TimedRoundEnd(rl::Learner& inner) : l_(inner) {}
  bool train = true;
  double end_round_s = 0;  // of the last round

  int team() const override { return l_.team(); }
  const rl::TeamSpec& spec() const override { return l_.spec(); }
  void begin_round(double progress) override {
    end_round_s = 0;
    l_.begin_round(progress);
  }
  void begin_episode(int env, const sim::Arena& arena, uint64_t seed) override { l_.begin_episode(env, arena, seed); }
  void observe(int env, const sim::Arena& arena, bool final) override { l_.observe(env, arena, final); }
  void act(std::span<const int> active, const rl::RolloutTasks& tasks, std::span<sim::UavAction> actions) override {
    l_.act(active, tasks, actions);
  }
  void before_step(int env, const sim::Arena& arena) override { l_.before_step(env, arena); }
  void add_transition(int env, const sim::Arena& arena) override { l_.add_transition(env, arena); }
  void end_episode(int env, const sim::Arena& arena) override { l_.end_episode(env, arena); }
  int64_t update_every() const override { return l_.update_every(); }
  void update() override { l_.update(); }
  void end_round() override {
    if (!train) return;
    const auto t0 = std::chrono::steady_clock::now();
    l_.end_round();
    end_round_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  rl::LearnerLosses round_losses() const override { return l_.round_losses(); }
  int64_t updates() const override { return l_.updates(); }
  int64_t transitions_stored() const override { return l_.transitions_stored(); }
  void save_spec(rl::SafetensorsWriter& w) const override { l_.save_spec(w); }
  void check_spec(const rl::SafetensorsFile& f, const std::string& path) const override { l_.check_spec(f, path); }
  size_t buffer_bytes() const override { return l_.buffer_bytes(); }
  size_t full_buffer_bytes() const override { return l_.full_buffer_bytes(); }
  void save(rl::SafetensorsWriter& w, bool with_buffer) const override { l_.save(w, with_buffer); }
  void load(const rl::SafetensorsFile& f, bool with_buffer) override { l_.load(f, with_buffer); }

 private:
  rl::Learner& l_;
};

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

// MAPPO: training rounds as `train --set algo=mappo` runs them (rl/training_rounds.h:
// the same envs, learner, blue side and rollout; end_round() = GAE and the PPO
// epochs, rl/mappo_learner.h), each followed by a round of rollouts alone (the same
// learner acting, its end_round() left out), so both medians see the same load.
void run_bench_train_mappo(const BenchTrainArgs& a, const sim::Scenario& s) {
  rl::TrainConfig defaults;
  defaults.algo = rl::Algorithm::Mappo;
  defaults.arch = rl::Architecture::Entity;
  defaults.residual = rl::Residual::None;
  defaults.bc_episodes = 0;
  defaults.envs = 8;
  defaults.max_steps = 500;
  rl::TrainConfig cfg = bench_config(a, defaults);
  cfg.episodes = std::max(cfg.episodes, (a.repeats * 2 + 1) * cfg.envs);
  std::unique_ptr<rl::TrainingRounds> rounds;
  try {
    rounds = std::make_unique<rl::TrainingRounds>(s, cfg);
  } catch (const rl::ConfigError& e) {
    throw CliError(std::string("bench train: ") + e.what(), 2);
  }
  TimedRoundEnd red(*rounds->red);
  rounds->learners.front() = &red;
  const auto* nets = rounds->red->actor_networks();
  std::printf("bench train --algo mappo: %s (%d v %d), %d learning agents, entity networks (%zu unit types), "
              "%d threads, load average %s\n",
              s.name.c_str(), s.red.size, s.blue.size, nets->num_agents(), nets->network_groups().size(), cfg.threads,
              load_average().c_str());
  std::printf("  round: %d envs x one episode of up to %d steps; PPO %d epochs x %d minibatches; blue %s\n", cfg.envs,
              cfg.max_steps, cfg.ppo_epochs, cfg.ppo_minibatches, cfg.blue.c_str());
  std::fflush(stdout);
  rl::RunCounters counters;
  // One round of env steps per wall-clock second; the first round warms pages and caches.
  auto round = [&](bool train, double* update_s) {
    red.train = train;
    const int64_t steps0 = counters.env_steps;
    const auto t0 = std::chrono::steady_clock::now();
    rounds->play_round(cfg.envs, cfg.episodes, counters);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    counters.episodes_done += cfg.envs;
    if (update_s) *update_s = red.end_round_s / wall;
    return double(counters.env_steps - steps0) / wall;
  };
  round(true, nullptr);
  std::vector<double> trained, alone, update_share;
  for (int r = 0; r < a.repeats; ++r) {
    double share = 0;
    trained.push_back(round(true, &share));
    update_share.push_back(share);
    alone.push_back(round(false, nullptr));
  }
  const double t = median(trained), b = median(alone);
  std::printf("  env steps/s while training (rollouts + PPO update): %.0f  (median of %d rounds; the update %.0f %% "
              "of a round)\n",
              t, a.repeats, 100.0 * median(update_share));
  std::printf("  env steps/s of rollouts alone (same policy acting, no update): %.0f  (median of %d rounds)\n", b,
              a.repeats);
  std::printf("  training / rollouts alone: %.2f\n", b > 0 ? t / b : 0.0);
  std::printf("  peak RSS %.1f MB\n", peak_rss_mb());
}

void run_bench_train(const BenchTrainArgs& a) {
  std::string path = a.scenario.empty() ? std::string(SKYISLE_SOURCE_DIR) + "/scenarios/" + std::to_string(a.agents) +
                                              "v" + std::to_string(a.agents) + "_rectangle.json"
                                        : a.scenario;
  sim::Scenario s = load_scenario_or_throw(path);
  if (a.repeats < 1 || a.updates < 1) throw CliError("bench train: --repeat and --updates must be >= 1", 2);
  rl::TrainConfig given;  // which algorithm: each has its own defaults below the flags
  try {
    a.flags->apply(given);
  } catch (const rl::ConfigError& e) {
    throw CliError(std::string("bench train: ") + e.what(), 2);
  }
  if (given.algo == rl::Algorithm::Mappo) return run_bench_train_mappo(a, s);
  const rl::TrainConfig cfg = bench_config(a);
  const int batch_size = cfg.batch_size, threads = cfg.threads;
  sim::Arena arena(s);
  rl::TeamSpec spec = rl::make_team_spec(arena, 0);
  rl::WorkerPool pool(threads);
  rl::MaddpgConfig mc;
  mc.max_batch = batch_size;
  const bool entity = cfg.arch == rl::Architecture::Entity;
  mc.arch = cfg.arch;
  mc.entity_width = cfg.entity_width;
  mc.update_agents = cfg.update_agents;
  rl::Maddpg m(spec.agents, mc, &pool, entity ? rl::make_entity_team(spec) : rl::EntityTeam{});
  const long long buffer =
      cfg.buffer_size != 0 ? cfg.buffer_size : std::max<long long>(batch_size, rl::auto_buffer_slots(spec.agents, true));
  size_t net_params = 0;
  for (const auto& g : m.network_groups())
    net_params += m.nets(g.front()).actor->num_params() + m.nets(g.front()).critic->num_params();
  rl::ReplayConfig rc;
  rc.capacity = size_t(buffer);
  rc.agents = spec.agents;
  rl::PrioritizedReplay replay(rc);
  std::printf("bench train: %s (%d v %d), %d learning agents, %s networks, critic input %d, batch %d, buffer %lld, "
              "%d threads\n",
              s.name.c_str(), s.red.size, s.blue.size, m.num_agents(), rl::enum_name(cfg.arch), m.critic_input(), batch_size,
              buffer, threads);
  std::printf("  network parameters (actors and critics%s): %zu\n", entity ? ", one set per unit type" : "", net_params);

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
  rl::ReplayBatchStorage batch(batch_size, replay.total_obs(), replay.total_act(), m.num_agents());
  rl::ReplayBatch view = batch.view();
  std::vector<float> prio(static_cast<size_t>(batch_size));
  sim::Rng rng(1);
  std::vector<double> upd_rates;
  for (int r = 0; r < a.repeats + 1; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int u = 0; u < a.updates; ++u) {
      replay.sample(batch_size, 0.4, rng, view);
      rl::MaddpgBatch mb{batch_size, view.obs, view.actions, view.returns, view.next_obs, view.discount, view.weights};
      m.update(mb, prio.data());
      replay.update_priorities(view.indices, prio.data(), batch_size);
    }
    double rate = a.updates / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) upd_rates.push_back(rate);  // the first repeat warms caches and pages
  }
  const double ups = median(upd_rates), sps = median(step_rates);
  // Peak probe right after the updates, so both see the same machine load.
  const double peak1 = sgemm_probe(pool, 1, 1024, a.repeats);
  const double peakN = threads > 1 ? sgemm_probe(pool, threads, 1024, a.repeats) : peak1;
  const double gflop = 2.0 * m.update_macs(batch_size) / 1e9;
  const double budget_steps = 100.0 * 13000.0;
  const double projected = budget_steps / sps + budget_steps / cfg.train_every / ups;
  std::printf("  gradient updates/s (batch %d): %.1f  (median of %d repeats of %d updates)\n", batch_size, ups,
              a.repeats, a.updates);
  // Agents whose gradients one update computes (entity networks: update_agents per type).
  int updated = 0;
  for (const auto& g : m.network_groups())
    updated += entity && cfg.update_agents > 0 ? std::min(cfg.update_agents, int(g.size())) : int(g.size());
  std::printf("  agent-updates/s:               %.1f  (%d agents per update)\n", ups * updated, updated);
  if (gflop > 0)
    std::printf("  update work: %.4f GFLOP (2 x multiply-adds of its network passes) -> %.1f GFLOP/s\n", gflop,
                gflop * ups);
  std::printf("  fp32 SGEMM peak (Eigen 1024^3): %.1f GFLOP/s on 1 thread, %.1f GFLOP/s on %d threads at once\n",
              peak1, peakN, threads);
  if (gflop > 0) std::printf("  update / SGEMM peak at %d threads: %.1f %%\n", threads, 100.0 * gflop * ups / peakN);
  std::printf("  env steps/s with actors acting: %.0f (median of %d repeats)\n", sps, a.repeats);
  std::printf("  paper budget 100 x 13000 steps, one update every %d steps: %.1f min projected\n", cfg.train_every,
              projected / 60.0);
  std::printf("  replay memory %.1f MB, peak RSS %.1f MB\n", replay.memory_bytes() / 1048576.0, peak_rss_mb());
  if (a.peer) {
    std::fflush(stdout);
    const double peer = run_peer(dims_o, dims_a, batch_size);
    if (peer > 0)
      std::printf("  skyisle %.1f updates/s vs PyTorch peer %.2f updates/s (best thread count): %.1f x\n", ups, peer,
                  ups / peer);
    else
      throw CliError("bench train --peer: the peer script failed (output above)", 1);
  }
}

}  // namespace

void add_bench_train_command(CLI::App& bench, CommandResult&) {
  auto a = std::make_shared<BenchTrainArgs>();
  CLI::App* c = bench.add_subcommand(
      "train",
      "MADDPG update throughput and GFLOP/s beside an SGEMM peak, rollout speed, memory; --algo mappo: env steps/s "
      "of MAPPO training rounds beside rollouts alone (README: Performance)");
  c->footer("Example: skyisle bench train --agents 7 --batch 256 --peer\n"
            "         skyisle bench train --algo mappo --envs 8 --max-steps 500 --ppo-epochs 5 --ppo-minibatches 2");
  c->add_option("--agents", a->agents, "Team size N of the N v N rectangle scenario (default 7)");
  c->add_option("--scenario", a->scenario, "Scenario file instead of --agents");
  c->add_option("--repeat", a->repeats, "Repeats for the medians (default 5)");
  c->add_option("--repeats", a->repeats)->group("");  // older spelling, hidden
  c->add_flag("--peer", a->peer,
              "Also run the PyTorch peer (bench/peer/run-peer.sh, OpenBLAS) on the same shapes and print the ratio");
  c->add_option("--updates", a->updates, "Updates per repeat (default 40)");
  a->flags = std::make_unique<ConfigFlags>(*c, kKeyFlags);
  c->callback([a] { run_bench_train(*a); });
}

}  // namespace skyisle::app
