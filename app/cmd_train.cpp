// app/cmd_train.cpp — `skyisle train SCENARIO ...`: the headless Rainbow-MADDPG
// trainer (rl/trainer.h). A progress bar on a terminal, plain lines otherwise.
#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/scenario_arg.h"
#include "rl/checkpoint.h"
#include "rl/train_config.h"
#include "rl/trainer.h"

namespace skyisle::app {
namespace {

struct TrainArgs {
  std::string scenario, variant, blue, config_file, out;
  int episodes = 0, max_steps = 0, threads = 0;
  double max_memory = 0;
  uint64_t seed = 0;
  std::vector<std::string> sets;
  bool resume = false;
  CLI::Option *o_variant = nullptr, *o_blue = nullptr, *o_episodes = nullptr, *o_max_steps = nullptr,
              *o_seed = nullptr, *o_threads = nullptr, *o_max_memory = nullptr;
};

// Set by SIGINT/SIGTERM; the trainer stops after the current round, checkpoints
// it and writes summary.json. A second signal ends the process at once.
std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // the second Ctrl-C uses the default action
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string format_eta(double s) {
  char buf[32];
  int t = int(s + 0.5);
  std::snprintf(buf, sizeof buf, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

void run_train(const TrainArgs& a) {
  sim::Scenario scenario = load_scenario_or_throw(a.scenario);
  namespace fs = std::filesystem;
  std::string out = a.out;
  rl::TrainConfig cfg;
  try {
    if (!a.config_file.empty()) cfg = rl::load_config_file(a.config_file);
    if (out.empty()) {
      std::string variant = a.o_variant->count() ? a.variant : std::string(rl::variant_name(cfg.variant));
      for (char& c : variant)
        if (c == '+') c = '-';
      out = "runs/" + scenario.name + "_" + variant;
    }
    // A resumed run starts from the run folder's own config; flags override it.
    if (a.resume && a.config_file.empty() && fs::exists(fs::path(out) / "config.json"))
      cfg = rl::load_config_file((fs::path(out) / "config.json").string());
    if (a.o_variant->count()) rl::set_value(cfg, "variant", a.variant);
    if (a.o_blue->count()) cfg.blue = a.blue;
    if (a.o_episodes->count()) cfg.episodes = a.episodes;
    if (a.o_max_steps->count()) cfg.max_steps = a.max_steps;
    if (a.o_seed->count()) cfg.seed = a.seed;
    if (a.o_threads->count()) cfg.threads = a.threads;
    if (a.o_max_memory->count()) cfg.max_memory_gb = a.max_memory;
    for (const auto& kv : a.sets) rl::apply_setting(cfg, kv);
    rl::validate_config(cfg);
  } catch (const rl::ConfigError& e) {
    throw CliError(e.what(), 2);
  }
  const bool tty = ::isatty(fileno(stderr));
  std::fprintf(stderr, "train: %s, variant %s, blue %s, %d episodes x <= %d steps, seed %llu -> %s\n",
               scenario.name.c_str(), rl::variant_name(cfg.variant), cfg.blue.c_str(), cfg.episodes, cfg.max_steps,
               (unsigned long long)cfg.seed, out.c_str());
  try {
    rl::Trainer trainer(scenario, cfg, out);
    trainer.stop_when(&g_stop);
    install_stop_handlers();
    auto on_episode = [&](const rl::EpisodeRow& r, const rl::TrainProgress& p) {
      if (tty) {
        const int width = 30;
        int filled = int(double(width) * p.episode / std::max(1, p.episodes));
        std::string bar(size_t(filled), '#');
        bar.resize(size_t(width), '.');
        std::fprintf(stderr, "\r[%s] ep %d/%d  %.0f steps/s  ETA %s  reward %.2f  preservation %.2f ", bar.c_str(),
                     p.episode, p.episodes, p.steps_per_s, format_eta(p.eta_s).c_str(), p.recent_reward,
                     p.recent_preservation);
        if (p.episode == p.episodes) std::fputc('\n', stderr);
      } else {
        std::fprintf(stderr,
                     "episode %d/%d env_steps %lld steps/s %.0f eta %s reward %.3f preservation %.3f "
                     "(recent10 reward %.3f preservation %.3f) updates %lld\n",
                     p.episode, p.episodes, (long long)p.env_steps, p.steps_per_s, format_eta(p.eta_s).c_str(),
                     r.avg_reward, r.preservation, p.recent_reward, p.recent_preservation, (long long)p.updates);
      }
      std::fflush(stderr);
    };
    auto on_message = [&](const std::string& m) { std::fprintf(stderr, "train: %s\n", m.c_str()); };
    rl::TrainSummary s = trainer.run(a.resume, on_episode, on_message);
    std::printf("trained %d episodes, %lld env steps, %lld updates in %.1f s; last 10 episodes: reward %.3f, "
                "preservation %.3f, win rate %.2f\ncheckpoint: %s\n",
                s.episodes, (long long)s.env_steps, (long long)s.updates, s.wall_s, s.recent_reward,
                s.recent_preservation, s.win_rate, s.last_checkpoint.c_str());
    if (s.interrupted)
      throw CliError("interrupted by a signal after episode " + std::to_string(s.episodes) +
                         "; continue with --resume --out " + out,
                     130);
  } catch (const rl::ConfigError& e) {
    throw CliError(e.what(), 2);
  } catch (const rl::CheckpointError& e) {
    throw CliError(e.what());
  } catch (const rl::TrainError& e) {
    throw CliError(e.what());
  }
}

}  // namespace

void add_train_command(CLI::App& app, CommandResult&) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* c = app.add_subcommand("train", "Train red with Rainbow-MADDPG (or an ablation variant), headless");
  c->footer("Example: skyisle train scenarios/5v5_rectangle.json --variant rainbow --blue rule --episodes 150 "
            "--max-steps 1000 --seed 1 --out runs/r1   (docs/training.md)");
  c->add_option("scenario", a->scenario, "Scenario JSON file")->required();
  a->o_variant = c->add_option("--variant", a->variant, "maddpg | maddpg+per | maddpg+per+nstep | rainbow");
  a->o_blue = c->add_option("--blue", a->blue, "Blue side: idle | random | rule | maddpg (learning alongside) | self (snapshots of red, docs/training.md) | CHECKPOINT");
  a->o_episodes = c->add_option("--episodes", a->episodes, "Episodes (paper Table 2: 100)");
  a->o_max_steps = c->add_option("--max-steps", a->max_steps, "Steps per episode (paper Table 2: 13000)");
  a->o_seed = c->add_option("--seed", a->seed, "Seed of the run");
  a->o_threads = c->add_option("--threads", a->threads, "Worker threads (default 2)");
  a->o_max_memory = c->add_option("--max-memory", a->max_memory,
                                  "Refuse to start when the run's estimated memory (printed at start) exceeds this many GB "
                                  "(config key max_memory_gb; default: 80 % of the memory available)");
  c->add_option("--set", a->sets, "Override a config key: --set key=value (repeatable)");
  c->add_option("--config", a->config_file, "Start from a JSON config (as written to RUN_DIR/config.json)");
  c->add_option("--out", a->out, "Run folder (default runs/SCENARIO_VARIANT)");
  c->add_flag("--resume", a->resume, "Continue the run in --out from its latest checkpoint");
  c->callback([a] { run_train(*a); });
}

}  // namespace skyisle::app
