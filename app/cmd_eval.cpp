// app/cmd_eval.cpp — `skyisle eval CHECKPOINT [--scenario S]`: the paper's
// evaluation (section 4: N island-capture missions), told apart by outcome:
// win, capture, loss and draw rates with Wilson 95 % intervals, average reward
// and preservation rate with Student-t 95 % intervals (app/statistics.h), kills
// and losses per mission, and one JSON row per mission. Battles run through
// sim::run_episode (sim/world/episode.h), the same loop and seeds as `skyisle simulate`.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/battle_output.h"
#include "app/commands.h"
#include "app/policy_arg.h"
#include "app/scenario_arg.h"
#include "app/statistics.h"
#include "rl/actor_policy.h"
#include "rl/checkpoint.h"
#include "sim/world/arena.h"
#include "sim/world/episode.h"
#include "sim/recording/recording.h"

namespace skyisle::app {
namespace {

struct EvalArgs {
  std::string checkpoint, scenario, record, blue = "rule", json_out;
  int episodes = 100, max_steps = 0;
  uint64_t seed = 12345;
};

nlohmann::ordered_json ci_json(const MeanCi& m) { return {{"mean", m.mean}, {"lo", m.lo}, {"hi", m.hi}}; }

// The evaluated scenario: --scenario, else the one stored in the checkpoint;
// `source` names where it came from (messages and the JSON).
sim::Scenario evaluated_scenario(const EvalArgs& a, const rl::LoadedPolicy& lp, std::string& source) {
  source = a.scenario;
  if (!a.scenario.empty()) return load_scenario_or_throw(a.scenario);
  if (lp.scenario_json.empty()) throw CliError(lp.path + ": metadata key 'scenario' absent; give --scenario");
  source = lp.path + " (metadata scenario)";
  sim::ScenarioLoad load = sim::parse_scenario(lp.scenario_json, source);
  if (!load.scenario) {
    std::string msg = "cannot use the checkpoint's scenario; give --scenario:";
    for (const auto& p : load.problems) msg += "\n  " + sim::format_problem(source, p);
    throw CliError(msg);
  }
  return *load.scenario;
}

void run_eval(const EvalArgs& a) {
  if (a.episodes < 1) throw CliError("--episodes must be >= 1", 2);
  if (a.max_steps < 0) throw CliError("--max-steps: must be >= 1, got " + std::to_string(a.max_steps), 2);
  rl::LoadedPolicy lp = load_policy_or_throw(a.checkpoint, "red", "");
  std::string scenario_source;
  sim::Scenario s = evaluated_scenario(a, lp, scenario_source);
  // Missions as long as the training episodes unless asked otherwise.
  if (a.max_steps > 0)
    s.max_steps = a.max_steps;
  else if (lp.config.max_steps > 0)
    s.max_steps = lp.config.max_steps;
  s.rewards = sim::evaluation_rewards(s.rewards);  // one definition of the reported reward
  sim::Arena arena(s);
  try {
    rl::fit_policy_to(lp, rl::make_team_spec(arena, 0, lp.spec.expert), "scenario " + scenario_source);
  } catch (const rl::CheckpointError& e) {
    throw CliError(e.what());
  }
  const std::string red_label = rl::checkpoint_label(lp, "red");
  rl::ActorPolicy red(*lp.nets, lp.spec, red_label);
  SidePolicy blue = make_side_policy(a.blue, 1, arena, "--blue", a.checkpoint);
  if (!a.record.empty()) prepare_record(a.record);

  std::vector<double> rewards, preservation, kills, losses;
  int wins = 0, captures = 0, defeats = 0, draws = 0;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int e = 0; e < a.episodes; ++e) {
    sim::RecordingWriter rec;
    const std::string path = a.record.empty() ? std::string() : record_path(a.record, e, a.episodes);
    sim::EpisodeObserver observer;
    if (!path.empty())
      observer = [&](const sim::Arena& ar, int step, std::span<const sim::UavAction> actions) {
        if (step == 0)
          rec.open(path, ar, red_label, blue.label);
        else
          rec.add_step(ar, actions);
      };
    const sim::EpisodeResult r =
        sim::run_episode(arena, red, *blue.policy, sim::episode_seeds(a.seed, uint64_t(e)), observer);
    if (rec.is_open()) rec.finish(arena);
    const sim::EpisodeMetrics& m = r.metrics[0];
    rewards.push_back(m.average_reward);
    preservation.push_back(m.preservation);
    kills.push_back(m.kills);
    losses.push_back(m.losses);
    wins += m.outcome == sim::Outcome::Win;
    defeats += m.outcome == sim::Outcome::Loss;
    draws += m.outcome == sim::Outcome::Draw;
    captures += m.captured;
    rows.push_back(episode_json(e, r, path));
  }
  // Student-t intervals, cut to the range the quantity can take.
  const double units = double(arena.team_size(0)), enemies = double(arena.team_size(1));
  const MeanCi rw = mean_ci95(rewards), p = clamp_ci(mean_ci95(preservation), 0.0, 1.0);
  const MeanCi k = clamp_ci(mean_ci95(kills), 0.0, enemies), l = clamp_ci(mean_ci95(losses), 0.0, units);
  const MeanCi w = wilson_ci95(wins, a.episodes), c = wilson_ci95(captures, a.episodes);
  const MeanCi lo = wilson_ci95(defeats, a.episodes), d = wilson_ci95(draws, a.episodes);
  const bool text = a.json_out != "-";
  if (text) {
    std::printf("eval %s on %s vs %s, %d missions of <= %d steps (seed %llu)\n", lp.path.c_str(), s.name.c_str(),
                blue.label.c_str(), a.episodes, s.max_steps, (unsigned long long)a.seed);
    std::printf("  reward: the reward table of %s, individual allocation, no shaping (docs/evaluation.md)\n",
                scenario_source.c_str());
    auto line = [](const char* what, const MeanCi& m, int count, int n) {
      if (count >= 0)
        std::printf("  %-18s %8.3f  95%% CI [%.3f, %.3f]  (%d of %d)\n", what, m.mean, m.lo, m.hi, count, n);
      else
        std::printf("  %-18s %8.3f  95%% CI [%.3f, %.3f]\n", what, m.mean, m.lo, m.hi);
    };
    line("win rate", w, wins, a.episodes);
    line("capture rate", c, captures, a.episodes);
    line("loss rate", lo, defeats, a.episodes);
    line("draw rate", d, draws, a.episodes);
    line("average reward", rw, -1, 0);
    line("preservation rate", p, -1, 0);
    line("kills / mission", k, -1, 0);
    line("losses / mission", l, -1, 0);
  }
  if (!a.json_out.empty()) {
    nlohmann::ordered_json out = {
        {"checkpoint", lp.path},
        {"scenario", scenario_source},
        {"scenario_name", s.name},
        {"red", red_label},
        {"blue", blue.label},
        {"seed", a.seed},
        {"max_steps", s.max_steps},
        {"reward_table", scenario_source + ": individual allocation, no shaping"},
        {"missions", a.episodes},
        {"wins", wins},
        {"captures", captures},
        {"defeats", defeats},
        {"draws", draws},
        {"win_rate", ci_json(w)},
        {"capture_rate", ci_json(c)},
        {"loss_rate", ci_json(lo)},
        {"draw_rate", ci_json(d)},
        {"average_reward", ci_json(rw)},
        {"preservation", ci_json(p)},
        {"kills", ci_json(k)},
        {"losses", ci_json(l)},
        {"episodes", rows}};
    // Atomic: `skyisle experiment` treats an existing eval.json as a finished run.
    write_json_output(a.json_out, out);
  }
}

}  // namespace

void add_eval_command(CLI::App& app, CommandResult&) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* c = app.add_subcommand(
      "eval", "Evaluate a checkpoint's red actors over N missions (paper section 4): win, capture, loss and "
              "draw rates, reward, preservation, kills and losses, with 95 % intervals");
  c->add_option("checkpoint", a->checkpoint, "Checkpoint (.safetensors), run folder or exported policy file")
      ->required();
  c->add_option("--scenario", a->scenario, "Scenario JSON file (default: the scenario stored in the checkpoint)");
  c->add_option("--episodes", a->episodes, "Missions (default 100)");
  c->add_option("--seed", a->seed,
                "Base seed; mission e: arena seed mix_seed(seed, e), policy seeds as in sim/world/episode.h "
                "(the same battles as `simulate --seed`)");
  c->add_option("--blue", a->blue,
                "Blue side: idle | random | rule (default) | maddpg (the co-trained blue side stored in "
                "CHECKPOINT) | PATH (a checkpoint, run folder or policy file whose red actors fly blue)");
  c->add_option("--max-steps", a->max_steps, "Steps per mission (default: the training max_steps)");
  c->add_option("--record", a->record,
                "Replays: a folder (battle_0000.skyrep, ...) or OUT.skyrep (OUT_0000.skyrep, ...); numbered by "
                "mission from 0");
  c->add_option("--json", a->json_out,
                "Write the figures ({\"mean\", \"lo\", \"hi\"}), counts and one row per mission as JSON to OUT "
                "('-': stdout, no text)");
  c->footer("Example: skyisle eval assets/policies/5v5_rectangle.safetensors --blue rule --episodes 100 "
            "--seed 7 --json eval.json");
  c->callback([a] { run_eval(*a); });
}

}  // namespace skyisle::app
