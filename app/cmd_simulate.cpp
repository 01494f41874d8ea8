// app/cmd_simulate.cpp — `skyisle simulate`: battles between scripted or trained
// sides, printed metrics, optional recording. Battles run through
// sim::run_episode with its seed derivation (sim/world/episode.h), the same as
// `skyisle eval`, so the same seed and policies fight the same battle in both.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/battle_output.h"
#include "app/policy_arg.h"
#include "app/scenario_arg.h"
#include "render/replay_renderer.h"
#include "sim/world/arena.h"
#include "sim/world/episode.h"
#include "sim/policy/policy.h"
#include "sim/recording/recording.h"

namespace skyisle::app {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string red, blue;  // empty: the scenario's team policy
  int episodes = 1;
  uint64_t seed = 1;
  int max_steps = 0;      // 0: the scenario's
  std::string record;
  std::string render_dir;  // frames of each recorded battle (record and render in one go)
  std::string video;       // .mp4 / .gif of each recorded battle
  int every = 1;
  std::string json;        // path, "-" for stdout
};

void run_simulate(const SimulateOptions& o, CommandResult& result) {
  sim::Scenario scenario = load_scenario_or_throw(o.scenario);
  if (o.max_steps < 0) throw CliError("--max-steps: must be >= 1, got " + std::to_string(o.max_steps));
  if (o.max_steps > 0) scenario.max_steps = o.max_steps;
  if (o.episodes < 1) throw CliError("--episodes: must be >= 1, got " + std::to_string(o.episodes));
  if (o.every < 1) throw CliError("--every: must be >= 1, got " + std::to_string(o.every));
  const bool rendering = !o.render_dir.empty() || !o.video.empty();
  // Rendering works from the recording, so a battle rendered is always also recorded.
  std::string record = o.record;
  if (rendering && record.empty())
    record = (o.render_dir.empty() ? std::string("battle") : o.render_dir + "/battle") + ".skyrep";
  if (!o.render_dir.empty()) {
    try {
      render::ensure_output_dir(o.render_dir);
    } catch (const std::exception& e) {
      throw CliError(std::string("--render: ") + e.what());
    }
  }
  scenario.rewards = sim::evaluation_rewards(scenario.rewards);  // the reward eval reports too
  sim::Arena arena(scenario);
  SidePolicy red = make_side_policy(o.red.empty() ? scenario.red.policy : o.red, 0, arena, "--red");
  SidePolicy blue = make_side_policy(o.blue.empty() ? scenario.blue.policy : o.blue, 1, arena, "--blue");
  if (!record.empty()) prepare_record(record);
  const std::string& red_name = red.label;
  const std::string& blue_name = blue.label;
  int wins[2] = {0, 0}, draws = 0;
  double sum_reward[2] = {0, 0}, sum_pres[2] = {0, 0};
  nlohmann::ordered_json all = nlohmann::ordered_json::array();

  for (int e = 0; e < o.episodes; ++e) {
    sim::RecordingWriter writer;
    const std::string path = record.empty() ? std::string() : record_path(record, e, o.episodes);
    sim::EpisodeObserver rec;
    if (!path.empty())
      rec = [&](const sim::Arena& a, int step, std::span<const sim::UavAction> actions) {
        if (step == 0)
          writer.open(path, a, red_name, blue_name);
        else
          writer.add_step(a, actions);
      };
    const sim::EpisodeResult r = sim::run_episode(arena, *red.policy, *blue.policy,
                                                  sim::episode_seeds(o.seed, uint64_t(e)), rec);
    if (writer.is_open()) writer.finish(arena);
    std::string rendered;
    if (rendering) {
      render::RenderOptions ro;
      ro.every = o.every;
      if (!o.render_dir.empty())
        ro.frames_dir = o.episodes == 1 ? o.render_dir : numbered_path(o.render_dir + "/episode", e);
      if (!o.video.empty()) ro.video_path = o.episodes == 1 ? o.video : numbered_path(o.video, e);
      try {
        const render::RenderReport rep = render::render_replay_to_frames(sim::read_recording(path), ro);
        rendered = " | rendered " + std::to_string(rep.frames) + " frames" +
                   (ro.frames_dir.empty() ? "" : " to " + ro.frames_dir) +
                   (ro.video_path.empty() ? "" : " and " + ro.video_path);
      } catch (const std::exception& ex) {
        throw CliError(std::string("render: ") + ex.what());
      }
    }

    const sim::EpisodeMetrics* m = r.metrics;
    const int winner = r.winner;
    if (winner >= 0) ++wins[winner]; else ++draws;
    for (int t = 0; t < 2; ++t) {
      sum_reward[t] += m[t].average_reward;
      sum_pres[t] += m[t].preservation;
    }
    if (!o.json.empty()) {
      all.push_back(episode_json(e, r, path));
      if (o.json == "-") continue;  // stdout carries the JSON only
    }
    std::printf(
        "episode %d seed %llu: %s (%s) after %d steps | red %s avg_reward %.2f preservation "
        "%.2f kills %d losses %d | blue %s avg_reward %.2f preservation %.2f kills %d losses %d%s%s\n",
        e, (unsigned long long)r.seeds.arena,
        winner == 0 ? "red wins" : winner == 1 ? "blue wins" : "draw",
        battle_end_name(m[0].end_reason), m[0].length, red_name.c_str(), m[0].average_reward,
        m[0].preservation, m[0].kills, m[0].losses, blue_name.c_str(), m[1].average_reward,
        m[1].preservation, m[1].kills, m[1].losses, path.empty() ? "" : " | recorded ",
        path.c_str());
    if (!rendered.empty()) std::printf("  %s\n", rendered.c_str() + 3);
  }
  const double n = o.episodes;
  if (!o.json.empty()) {
    nlohmann::ordered_json out = {{"scenario", o.scenario}, {"red_policy", red_name},
                                  {"blue_policy", blue_name}, {"seed", o.seed},
                                  {"summary",
                                   {{"red_wins", wins[0]}, {"blue_wins", wins[1]}, {"draws", draws},
                                    {"red_avg_reward", sum_reward[0] / n}, {"blue_avg_reward", sum_reward[1] / n},
                                    {"red_preservation", sum_pres[0] / n}, {"blue_preservation", sum_pres[1] / n}}},
                                  {"episodes", all}};
    write_json_output(o.json, out);
  }
  if (o.json != "-" && o.episodes > 1) {
    std::printf(
        "summary over %d episodes: red (%s) wins %d, blue (%s) wins %d, draws %d | mean avg_reward "
        "red %.2f blue %.2f | mean preservation red %.2f blue %.2f\n",
        o.episodes, red_name.c_str(), wins[0], blue_name.c_str(), wins[1], draws, sum_reward[0] / n,
        sum_reward[1] / n, sum_pres[0] / n, sum_pres[1] / n);
  }
  result.exit_code = 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, CommandResult& result) {
  auto opts = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "run scripted battles and print outcome and metrics");
  cmd->add_option("scenario", opts->scenario, "scenario JSON file")->required();
  cmd->add_option("--red", opts->red,
                  std::string("red policy: ") + sim::scripted_policy_names() +
                      ", or a checkpoint / run folder / exported policy file whose red actors fly red");
  cmd->add_option("--blue", opts->blue,
                  std::string("blue policy: ") + sim::scripted_policy_names() +
                      ", or a checkpoint / run folder / policy file whose red actors fly blue (side-symmetric frame)");
  cmd->add_option("--episodes", opts->episodes, "number of episodes")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "base seed; episode e: arena seed mix_seed(seed, e), policy seeds as in sim/world/episode.h")->capture_default_str();
  cmd->add_option("--max-steps", opts->max_steps, "override the scenario's max_steps");
  cmd->add_option("--record", opts->record, "OUT.skyrep (OUT_0000.skyrep, OUT_0001.skyrep, ... when several episodes) or a folder (battle_0000.skyrep, ...); numbered by episode from 0");
  cmd->add_option("--render", opts->render_dir, "render each recorded battle to PNG frames in DIR");
  cmd->add_option("--video", opts->video, "render each recorded battle to a video (.mp4 or .gif; needs ffmpeg)");
  cmd->add_option("--every", opts->every, "with --render/--video: draw every K-th step")->capture_default_str();
  cmd->add_option("--json", opts->json, "write per-episode metrics and the summary as JSON to OUT ('-': stdout, no text)");
  cmd->footer("Example: skyisle simulate scenarios/5v5_rectangle.json --red assets/policies/5v5_rectangle.safetensors "
              "--blue rule --episodes 10 --seed 1 --json out.json");
  cmd->callback([opts, &result] { run_simulate(*opts, result); });
}

}  // namespace skyisle::app
