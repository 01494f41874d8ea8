// app/cmd_eval.cpp — `skyisle eval CHECKPOINT --scenario S`: the paper's
// evaluation (section 4: N island-capture missions): average reward and
// preservation rate with 95 % Student-t intervals, win and capture rates with
// Wilson intervals; optionally one .skyrep replay per battle.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "rl/trainer.h"
#include "app/scenario_arg.h"
#include "app/statistics.h"
#include "rl/actor_policy.h"
#include "rl/checkpoint.h"
#include "sim/arena.h"
#include "sim/policy.h"
#include "sim/replay.h"

namespace skyisle::app {
namespace {

struct EvalArgs {
  std::string checkpoint, scenario, record, blue = "rule", json_out;
  int episodes = 100, max_steps = 0;
  uint64_t seed = 12345;
};

void run_eval(const EvalArgs& a) {
  sim::Scenario s = load_scenario_or_throw(a.scenario);
  if (a.episodes < 1) throw CliError("--episodes must be >= 1", 2);
  rl::LoadedPolicy lp;
  try {
    lp = rl::load_policy(a.checkpoint, "red", 1);
  } catch (const rl::CheckpointError& e) {
    throw CliError(e.what());
  }
  // Missions as long as the training episodes unless asked otherwise.
  s.max_steps = a.max_steps > 0 ? a.max_steps : lp.config.max_steps;
  // The scenario's own reward allocation (Table 1 as is by default) for every
  // policy, so average rewards are comparable whatever allocation trained them
  // (rainbow trains on dynamic difference rewards, paper 2.1.3).
  sim::Arena arena(s);
  rl::TeamSpec env = rl::make_team_spec(arena, 0);
  try {
    rl::check_team_compatible(lp.spec, env, lp.path, "scenario " + a.scenario);
  } catch (const rl::CheckpointError& e) {
    throw CliError(e.what());
  }
  rl::ActorPolicy red(*lp.nets, lp.spec, "maddpg");
  std::unique_ptr<sim::Policy> blue = sim::make_policy(a.blue);
  std::unique_ptr<rl::LoadedPolicy> blue_nets;
  if (!blue) {
    try {
      blue_nets = std::make_unique<rl::LoadedPolicy>(rl::load_policy(a.blue, "red", 1));
      rl::check_team_compatible(blue_nets->spec, rl::make_team_spec(arena, 1), blue_nets->path, "the blue side");
    } catch (const rl::CheckpointError& e) {
      throw CliError("--blue: " + std::string(e.what()));
    }
    blue = std::make_unique<rl::ActorPolicy>(*blue_nets->nets, blue_nets->spec, "checkpoint");
  }
  namespace fs = std::filesystem;
  if (!a.record.empty()) {
    std::error_code ec;
    fs::create_directories(a.record, ec);
    if (ec) throw CliError(a.record + ": cannot create the replay folder");
  }
  std::vector<double> rewards, preservation;
  int wins = 0, captures = 0, kills = 0, losses = 0;
  std::vector<sim::UavAction> actions(size_t(arena.num_uavs()));
  const size_t NR = size_t(arena.team_size(0));
  for (int e = 0; e < a.episodes; ++e) {
    const uint64_t seed = sim::mix_seed(a.seed, uint64_t(e));
    arena.reset(seed);
    red.reset(arena, 0, sim::mix_seed(seed, 1));
    blue->reset(arena, 1, sim::mix_seed(seed, 2));
    sim::ReplayWriter rec;
    if (!a.record.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "battle_%04d.skyrep", e + 1);
      rec.open((fs::path(a.record) / name).string(), arena, "maddpg:" + lp.path, blue->name());
    }
    std::span<sim::UavAction> all(actions);
    while (!arena.state().done()) {
      red.act(arena, 0, all.subspan(0, NR));
      blue->act(arena, 1, all.subspan(NR));
      arena.step(actions);
      if (rec.is_open()) rec.add_step(arena, actions);
    }
    if (rec.is_open()) rec.finish(arena);
    sim::EpisodeMetrics m = arena.metrics(0);
    rewards.push_back(m.average_reward);
    preservation.push_back(m.preservation);
    wins += m.outcome == sim::Outcome::Win;
    captures += m.captured;
    kills += m.kills;
    losses += m.losses;
  }
  MeanCi r = mean_ci95(rewards), p = mean_ci95(preservation);
  MeanCi w = wilson_ci95(wins, a.episodes), c = wilson_ci95(captures, a.episodes);
  std::printf("eval %s on %s vs %s, %d missions (seed %llu)\n", lp.path.c_str(), s.name.c_str(), blue->name(),
              a.episodes, (unsigned long long)a.seed);
  std::printf("  average reward     %8.3f  95%% CI [%.3f, %.3f]\n", r.mean, r.lo, r.hi);
  std::printf("  preservation rate  %8.3f  95%% CI [%.3f, %.3f]\n", p.mean, p.lo, p.hi);
  std::printf("  win rate           %8.3f  95%% CI [%.3f, %.3f]\n", w.mean, w.lo, w.hi);
  std::printf("  capture rate       %8.3f  95%% CI [%.3f, %.3f]\n", c.mean, c.lo, c.hi);
  std::printf("  kills / mission    %8.3f   losses / mission %.3f\n", double(kills) / a.episodes,
              double(losses) / a.episodes);
  if (!a.json_out.empty()) {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "{\"checkpoint\": \"%s\", \"scenario\": \"%s\", \"blue\": \"%s\", \"episodes\": %d,\n"
                  " \"average_reward\": [%.6f, %.6f, %.6f],\n \"preservation\": [%.6f, %.6f, %.6f],\n"
                  " \"win_rate\": [%.6f, %.6f, %.6f],\n \"capture_rate\": [%.6f, %.6f, %.6f]}\n",
                  lp.path.c_str(), s.name.c_str(), blue->name(), a.episodes, r.mean, r.lo, r.hi, p.mean, p.lo,
                  p.hi, w.mean, w.lo, w.hi, c.mean, c.lo, c.hi);
    // Atomic: `skyisle experiment` treats an existing eval.json as a finished run.
    try {
      rl::write_file_atomic(a.json_out, buf);
    } catch (const std::exception& e) {
      throw CliError(a.json_out + ": cannot write: " + e.what());
    }
  }
}

}  // namespace

void add_eval_command(CLI::App& app, CommandResult&) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* c = app.add_subcommand("eval", "Evaluate a checkpoint's red actors over N missions (paper section 4)");
  c->add_option("checkpoint", a->checkpoint, "Checkpoint (.safetensors) or run folder")->required();
  c->add_option("--scenario", a->scenario, "Scenario JSON file")->required();
  c->add_option("--episodes", a->episodes, "Missions (default 100)");
  c->add_option("--seed", a->seed, "Seed of the missions");
  c->add_option("--blue", a->blue, "Blue side: idle | random | rule | CHECKPOINT (default rule)");
  c->add_option("--max-steps", a->max_steps, "Steps per mission (default: the training max_steps)");
  c->add_option("--record", a->record, "Write one .skyrep replay per battle into this folder");
  c->add_option("--json", a->json_out, "Also write the figures as JSON");
  c->callback([a] { run_eval(*a); });
}

}  // namespace skyisle::app
