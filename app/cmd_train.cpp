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
#include "app/config_flags.h"
#include "app/scenario_arg.h"
#include "rl/checkpoint.h"
#include "rl/train_config.h"
#include "rl/train_recipe.h"
#include "rl/trainer.h"

namespace skyisle::app {
namespace {

// The flags that are config keys (app/config_flags.h).
constexpr ConfigFlag kKeyFlags[] = {
    {"--variant", "variant", "V",
     "The paper's ablation (Figure 6), one config key: maddpg | maddpg+per (adds PER) | maddpg+per+nstep "
     "(adds n-step returns) | rainbow (adds the BC warm start and dynamic reward allocation; the default)"},
    {"--blue", "blue", "P",
     "Blue side: idle | random | rule | maddpg (learning alongside) | self (snapshots of red, docs/training.md) | "
     "CHECKPOINT (default rule)"},
    {"--episodes", "episodes", "N", "Episodes (default recipe: 20000 at 5v5, 6000 at 7v7, 1500 elsewhere; paper Table 2: 100)"},
    {"--max-steps", "max_steps", "T", "Steps per episode (default recipe: 1000; paper Table 2: 13000)"},
    {"--seed", "seed", "S", "Seed of the run (default recipe: 41 at 5v5 and 7v7, 12 elsewhere; otherwise 1)"},
    {"--threads", "threads", "N", "Worker threads (default recipe: 2 at 5v5 and 7v7, 1 elsewhere; otherwise 2)"},
    {"--max-memory", "max_memory_gb", "GB",
     "Refuse to start when the run's estimated memory (printed at start) exceeds this many GB "
     "(config key max_memory_gb; default: 80 % of the memory available; ulimit -v, ulimit -d and the cgroup's "
     "memory limit apply as well)"},
};

struct TrainArgs {
  std::string scenario, recipe, config_file, out;
  std::unique_ptr<ConfigFlags> flags;
  std::vector<std::string> sets;
  bool resume = false, config_reference = false;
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

// The from-scratch recipe of each red team size at which its run beats the rule
// expert (docs/training.md "From scratch"; assets/policies/README.md).
struct ScratchDefault {
  int size;
  const char* recipe;
};
constexpr ScratchDefault kScratchDefaults[] = {{5, "scratch-mappo"}, {7, "scratch-mappo-7v7"}};

// The recipe `train` runs when given neither --recipe nor --config
// (docs/training.md "The default recipe"): the from-scratch recipe at the sizes
// above, else residual-capture-NvN when one is shipped for the scenario's red team
// size N, residual-capture otherwise.
bool is_scratch_default(const std::string& recipe) {
  for (const ScratchDefault& d : kScratchDefaults)
    if (recipe == d.recipe) return true;
  return false;
}

std::string default_recipe_name(const sim::Scenario& scenario) {
  for (const ScratchDefault& d : kScratchDefaults)
    if (scenario.red.size == d.size && scenario.blue.size == d.size) return d.recipe;
  const std::string n = std::to_string(scenario.red.size);
  const std::string sized = "residual-capture-" + n + "v" + n;
  for (const rl::Recipe& r : rl::shipped_recipes())
    if (r.name == sized) return sized;
  return "residual-capture";
}

// gamma against the capture: 1/(1-gamma) is the look-ahead of the discounted
// return; a capture pays capture_steps held steps after the island is reached.
// Steps the discount looks ahead, 1 / (1 - gamma), with a tolerance: for 0.995
// the double is 199.99999999999997, a horizon of 200 steps.
double look_ahead_steps(const rl::TrainConfig& cfg) { return cfg.gamma < 1 ? 1.0 / (1.0 - cfg.gamma) + 1e-6 : 1e300; }

std::string horizon_line(const rl::TrainConfig& cfg, const sim::Scenario& scenario) {
  const double look_ahead = look_ahead_steps(cfg);
  const int capture = scenario.capture.capture_steps;
  char buf[256];
  std::snprintf(buf, sizeof buf, "gamma %g looks about %.0f steps ahead, %s the %d-step capture", cfg.gamma,
                look_ahead, look_ahead >= capture ? "past" : "short of", capture);
  return buf;
}

// A recipe or config file must make a valid config on what lies below it; the
// message names the file.
void validate_layer(const rl::TrainConfig& cfg, const std::string& source) {
  try {
    rl::validate_config(cfg);
  } catch (const rl::ConfigError& e) {
    throw rl::ConfigError(source + ": " + e.what());
  }
}

// The run's config, layered (docs/training.md "Recipes"): defaults < --recipe <
// --config (or, on --resume without --config, the run folder's config.json in
// place of both) < the key flags < --set. Sets `out` when it is empty and
// collects in `given` the keys named by a recipe, a partial config file or the
// command line.
rl::TrainConfig resolve_config(const TrainArgs& a, const sim::Scenario& scenario, std::string& out,
                               std::vector<std::string>& given, std::string& recipe_used) {
  namespace fs = std::filesystem;
  rl::TrainConfig cfg;
  if (!a.recipe.empty()) {
    const rl::Recipe r = rl::find_recipe(a.recipe);
    rl::apply_recipe(cfg, r, &given);
    validate_layer(cfg, r.name);
    recipe_used = r.name;
  } else if (a.config_file.empty()) {
    // No recipe and no config: the default recipe, one that beats the rule
    // expert (docs/training.md "The default recipe"). Its keys are defaults,
    // not the user's choice, so they draw no no-effect warnings.
    const rl::Recipe r = rl::find_recipe(default_recipe_name(scenario));
    rl::apply_recipe(cfg, r, nullptr);
    validate_layer(cfg, r.name);
    recipe_used = r.name + " (the default)";
  }
  if (!a.config_file.empty()) {
    std::vector<std::string> file_keys;
    rl::apply_config_json(cfg, rl::read_config_text(a.config_file), a.config_file, &file_keys);
    // A run's config.json sets every key: only its values that differ from the
    // defaults count then; a partial file names the keys it means.
    if (file_keys.size() < rl::config_keys().size()) given.insert(given.end(), file_keys.begin(), file_keys.end());
    validate_layer(cfg, a.config_file);
  }
  if (out.empty()) {
    const std::string* flag_variant = a.flags->given("variant");
    std::string variant = flag_variant ? *flag_variant : std::string(rl::variant_name(cfg.variant));
    for (char& c : variant)
      if (c == '+') c = '-';
    out = "runs/" + scenario.name + "_" + variant;
  }
  // A resumed run starts from the run folder's own config; flags override it.
  if (a.resume && a.config_file.empty() && fs::exists(fs::path(out) / "config.json")) {
    cfg = rl::load_config_file((fs::path(out) / "config.json").string());
    given.clear();
    recipe_used = (fs::path(out) / "config.json").string();
  }
  a.flags->apply(cfg, &given);
  for (const auto& kv : a.sets) {
    rl::apply_setting(cfg, kv);
    given.push_back(kv.substr(0, kv.find('=')));
  }
  try {
    rl::validate_config(cfg);
  } catch (const rl::ConfigError& e) {
    // The default recipe's keys (residual actors, or MAPPO on entity networks,
    // no warm start) were not the user's: say where they came from and how to
    // start from the paper's instead.
    if (a.recipe.empty() && a.config_file.empty() && !a.resume) {
      const std::string name = default_recipe_name(scenario);
      throw rl::ConfigError(std::string(e.what()) + " (the default recipe " + name +
                            (is_scratch_default(name) ? " sets algo=mappo on entity networks" : " sets residual actors") +
                            "; --recipe paper-table2 starts from the paper's Table 2 instead)");
    }
    throw;
  }
  return cfg;
}

void run_train(const TrainArgs& a) {
  if (a.config_reference) {
    std::fputs(rl::config_reference_markdown().c_str(), stdout);
    return;
  }
  if (a.scenario.empty()) throw CliError("train: no scenario file given (or --config-reference)", 2);
  sim::Scenario scenario = load_scenario_or_throw(a.scenario);
  std::string out = a.out;
  std::vector<std::string> given;
  rl::TrainConfig cfg;
  std::string recipe_used;
  try {
    cfg = resolve_config(a, scenario, out, given, recipe_used);
  } catch (const rl::ConfigError& e) {
    throw CliError(e.what(), 2);
  }
  for (const std::string& w : rl::ineffective_settings(cfg, given)) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const bool tty = ::isatty(fileno(stderr));
  // MAPPO has no MADDPG variant: name the algorithm instead.
  const std::string learner = cfg.algo == rl::Algorithm::Mappo ? std::string("algo mappo")
                                                               : std::string("variant ") + rl::variant_name(cfg.variant);
  std::fprintf(stderr, "train: %s, %s, blue %s, %d episodes x <= %d steps, seed %llu -> %s\n",
               scenario.name.c_str(), learner.c_str(),
               cfg.league ? "a league (the rule expert and snapshots of red, PFSP)" : cfg.blue.c_str(), cfg.episodes,
               cfg.max_steps,
               (unsigned long long)cfg.seed, out.c_str());
  // What a user cannot see from the flags (docs/training.md "Horizon and update
  // cadence"): the recipe, and whether the discount reaches a capture.
  std::fprintf(stderr, "train: config %s; %s\n", recipe_used.empty() ? "from the defaults and flags" : recipe_used.c_str(),
               horizon_line(cfg, scenario).c_str());
  if (look_ahead_steps(cfg) < scenario.capture.capture_steps)
    std::fprintf(stderr,
                 "warning: with this gamma a capture is out of sight; the agents learn to avoid losses, and they "
                 "rarely win against blue=rule (docs/training.md \"Horizon and update cadence\")\n");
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

// The footer of `train --help`: the shipped recipes, one line each, and the order of the layers.
std::string train_footer() {
  std::string f = "Recipes (--recipe NAME, shipped in recipes/ and built into skyisle; or --recipe PATH.json):\n";
  for (const rl::Recipe& r : rl::shipped_recipes()) {
    char line[512];
    std::snprintf(line, sizeof line, "  %-22s %s\n", r.name.c_str(), r.description.c_str());
    f += line;
  }
  f += "Without --recipe or --config, train runs the default recipe, which beats the rule expert: at 5v5\n"
       "scratch-mappo, learned from scratch (MAPPO in a league, 20000 episodes, the best checkpoint by validation in\n"
       "RUN_DIR/checkpoints/best.safetensors; docs/training.md \"From scratch\"); at 7v7 scratch-mappo-7v7, the same\n"
       "from the shipped 5v5 from-scratch policy (init_from, 6000 episodes); residual-capture\n"
       "at other team sizes (docs/training.md \"The default recipe\"): variant rainbow, blue rule,\n"
       "1500 episodes x <= 1000 steps, gamma 0.999, seed 12, 1 thread, a checkpoint every 125\n"
       "episodes (the replay buffer in the latest only). Under the recipes, the keys'\n"
       "defaults are the paper's Table 2 (--recipe paper-table2: rainbow, blue rule, 100 episodes x <= 13000 steps,\n"
       "gamma 0.95, seed 1, 2 threads), whose agents hide and lose to the expert. The start of a run prints the config,\n"
       "horizon and checkpoint sizes it uses.\n"
       "Settings apply in this order, later ones winning: defaults (or the default recipe) < --recipe < --config <\n"
       "the flags above < --set.\n"
       "--variant is one config key (the ablation switch), not a recipe; recipes set many keys. Every key, its\n"
       "range and when it has an effect: docs/train-config-reference.md (--config-reference); a key set where it\n"
       "has no effect draws a warning.\n"
       "Example: skyisle train scenarios/5v5_rectangle.json --out runs/scratch5   (the default recipe; then\n"
       "         skyisle eval runs/scratch5/checkpoints/best.safetensors --blue rule --episodes 100 --seed 999)\n"
       "Example: skyisle train scenarios/5v5_rectangle.json --recipe paper-table2 --episodes 2 --out runs/paper";
  return f;
}

}  // namespace

void add_train_command(CLI::App& app, CommandResult&) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* c = app.add_subcommand("train", "Train red with Rainbow-MADDPG (or an ablation variant) or MAPPO, headless");
  c->footer(train_footer());
  c->add_option("scenario", a->scenario, "Scenario JSON file (required unless --config-reference)");
  c->add_option("--recipe", a->recipe, "Start from a named config (listed below) or a recipe file");
  a->flags = std::make_unique<ConfigFlags>(*c, kKeyFlags);
  c->add_option("--set", a->sets, "Override a config key: --set key=value (repeatable)");
  c->add_option("--config", a->config_file,
                "A JSON config (as written to RUN_DIR/config.json; a partial one sets only its keys)");
  c->add_option("--out", a->out, "Run folder (default runs/SCENARIO_VARIANT)");
  c->add_flag("--resume", a->resume, "Continue the run in --out from its latest checkpoint");
  c->add_flag("--config-reference", a->config_reference,
              "Print the reference of every config key (docs/train-config-reference.md) and exit");
  c->callback([a] { run_train(*a); });
}

}  // namespace skyisle::app
