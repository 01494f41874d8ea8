// app/cmd_simulate.cpp — `skyisle simulate`: scripted battles, printed metrics,
// optional recording. Episode e of a run uses seed mix_seed(seed, e), so a single
// episode can be re-run alone with the seed printed beside it.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/scenario_arg.h"
#include "render/replay_renderer.h"
#include "sim/arena.h"
#include "sim/policy.h"
#include "sim/replay.h"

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
  bool json = false;
};

const char* outcome_name(sim::Outcome o) {
  switch (o) {
    case sim::Outcome::Win: return "win";
    case sim::Outcome::Loss: return "loss";
    default: return "draw";
  }
}

const char* end_reason_name(sim::EndReason r) {
  switch (r) {
    case sim::EndReason::Elimination: return "elimination";
    case sim::EndReason::Capture: return "capture";
    case sim::EndReason::TimeLimit: return "time limit";
    default: return "running";
  }
}

nlohmann::json metrics_json(const sim::EpisodeMetrics& m) {
  return {{"average_reward", m.average_reward}, {"preservation", m.preservation},
          {"outcome", outcome_name(m.outcome)}, {"captured", m.captured},
          {"kills", m.kills}, {"losses", m.losses}, {"shots", m.shots}, {"hits", m.hits},
          {"failed_attacks", m.failed_attacks}, {"detections", m.detections},
          {"length", m.length}};
}

// OUT.skyrep for one episode, OUT_0003.skyrep style for several.
std::string record_path(const std::string& base, int episode, int episodes) {
  if (episodes == 1) return base;
  std::string stem = base, ext;
  auto dot = base.rfind('.');
  if (dot != std::string::npos && base.find('/', dot) == std::string::npos) {
    stem = base.substr(0, dot);
    ext = base.substr(dot);
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "_%04d", episode);
  return stem + buf + ext;
}

std::unique_ptr<sim::Policy> policy_or_throw(const std::string& name, const char* side) {
  auto p = sim::make_policy(name);
  if (!p)
    throw CliError(std::string("--") + side + ": unknown policy '" + name + "' (choose one of: " +
                   sim::scripted_policy_names() + ")");
  return p;
}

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
  const std::string red_name = o.red.empty() ? scenario.red.policy : o.red;
  const std::string blue_name = o.blue.empty() ? scenario.blue.policy : o.blue;
  auto red = policy_or_throw(red_name, "red");
  auto blue = policy_or_throw(blue_name, "blue");

  sim::Arena arena(scenario);
  std::vector<sim::UavAction> actions(size_t(arena.num_uavs()));
  const size_t n_red = size_t(arena.team_size(0));
  int wins[2] = {0, 0}, draws = 0;
  double sum_reward[2] = {0, 0}, sum_pres[2] = {0, 0};
  nlohmann::json all = nlohmann::json::array();

  for (int e = 0; e < o.episodes; ++e) {
    const uint64_t episode_seed = sim::mix_seed(o.seed, uint64_t(e));
    arena.reset(episode_seed);
    red->reset(arena, 0, sim::mix_seed(episode_seed, 101));
    blue->reset(arena, 1, sim::mix_seed(episode_seed, 202));
    sim::ReplayWriter writer;
    std::string path;
    if (!record.empty()) {
      path = record_path(record, e, o.episodes);
      writer.open(path, arena, red_name, blue_name);
    }
    while (!arena.state().done()) {
      std::span<sim::UavAction> all_actions(actions);
      red->act(arena, 0, all_actions.first(n_red));
      blue->act(arena, 1, all_actions.subspan(n_red));
      arena.step(actions);
      if (writer.is_open()) writer.add_step(arena, actions);
    }
    if (writer.is_open()) writer.finish(arena);
    std::string rendered;
    if (rendering) {
      render::RenderOptions ro;
      ro.every = o.every;
      if (!o.render_dir.empty())
        ro.frames_dir = o.episodes == 1 ? o.render_dir : record_path(o.render_dir + "/episode", e, o.episodes);
      if (!o.video.empty()) ro.video_path = record_path(o.video, e, o.episodes);
      try {
        const render::RenderReport rep = render::render_replay_to_frames(sim::read_replay(path), ro);
        rendered = " | rendered " + std::to_string(rep.frames) + " frames" +
                   (ro.frames_dir.empty() ? "" : " to " + ro.frames_dir) +
                   (ro.video_path.empty() ? "" : " and " + ro.video_path);
      } catch (const std::exception& ex) {
        throw CliError(std::string("render: ") + ex.what());
      }
    }

    const sim::EpisodeMetrics m[2] = {arena.metrics(0), arena.metrics(1)};
    const int winner = arena.state().winner;
    if (winner >= 0) ++wins[winner]; else ++draws;
    for (int t = 0; t < 2; ++t) {
      sum_reward[t] += m[t].average_reward;
      sum_pres[t] += m[t].preservation;
    }
    if (o.json) {
      all.push_back({{"episode", e}, {"seed", episode_seed},
                     {"winner", winner == 0 ? "red" : winner == 1 ? "blue" : "draw"},
                     {"end", end_reason_name(m[0].end_reason)}, {"length", m[0].length},
                     {"red", metrics_json(m[0])}, {"blue", metrics_json(m[1])},
                     {"record", path}});
    } else {
      std::printf(
          "episode %d seed %llu: %s (%s) after %d steps | red %s avg_reward %.2f preservation "
          "%.2f kills %d losses %d | blue %s avg_reward %.2f preservation %.2f kills %d losses %d%s%s\n",
          e, (unsigned long long)episode_seed,
          winner == 0 ? "red wins" : winner == 1 ? "blue wins" : "draw",
          end_reason_name(m[0].end_reason), m[0].length, red_name.c_str(), m[0].average_reward,
          m[0].preservation, m[0].kills, m[0].losses, blue_name.c_str(), m[1].average_reward,
          m[1].preservation, m[1].kills, m[1].losses, path.empty() ? "" : " | recorded ",
          path.c_str());
      if (!rendered.empty()) std::printf("  %s\n", rendered.c_str() + 3);
    }
  }
  const double n = o.episodes;
  if (o.json) {
    nlohmann::json out = {{"scenario", o.scenario}, {"red_policy", red_name},
                          {"blue_policy", blue_name}, {"seed", o.seed}, {"episodes", all},
                          {"summary",
                           {{"red_wins", wins[0]}, {"blue_wins", wins[1]}, {"draws", draws},
                            {"red_avg_reward", sum_reward[0] / n}, {"blue_avg_reward", sum_reward[1] / n},
                            {"red_preservation", sum_pres[0] / n}, {"blue_preservation", sum_pres[1] / n}}}};
    std::printf("%s\n", out.dump(2).c_str());
  } else if (o.episodes > 1) {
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
  cmd->add_option("--red", opts->red, std::string("red policy: ") + sim::scripted_policy_names());
  cmd->add_option("--blue", opts->blue, std::string("blue policy: ") + sim::scripted_policy_names());
  cmd->add_option("--episodes", opts->episodes, "number of episodes")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "base seed; episode e uses mix_seed(seed, e)")->capture_default_str();
  cmd->add_option("--max-steps", opts->max_steps, "override the scenario's max_steps");
  cmd->add_option("--record", opts->record, "write a .skyrep replay (OUT_0003.skyrep per episode when several)");
  cmd->add_option("--render", opts->render_dir, "render each recorded battle to PNG frames in DIR");
  cmd->add_option("--video", opts->video, "render each recorded battle to a video (.mp4 or .gif; needs ffmpeg)");
  cmd->add_option("--every", opts->every, "with --render/--video: draw every K-th step")->capture_default_str();
  cmd->add_flag("--json", opts->json, "print JSON instead of text");
  cmd->callback([opts, &result] { run_simulate(*opts, result); });
}

}  // namespace skyisle::app
