// app/cmd_replay.cpp — `skyisle replay info|verify|export FILE` (format: sim/recording/recording.h).
// Every failure (missing, truncated, corrupted file; a re-simulation mismatch; an
// unwritable output) becomes a CliError: one clear line on stderr and exit 1.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/battle_output.h"
#include "app/commands.h"
#include "sim/io/atomic_file.h"
#include "sim/recording/recording.h"

namespace skyisle::app {
namespace {

struct ReplayOptions {
  std::string file;
  std::string format = "json";
  std::string out;
  bool json = false;
};

sim::Recording load(const std::string& path) {
  try {
    return sim::read_recording(path);
  } catch (const sim::RecordingError& e) {
    throw CliError(e.what());
  }
}

// The words `replay info` and `replay export` print ("time limit", "not finished");
// simulate and eval write battle_end_name's identifiers (battle_output.h).
const char* end_reason_text(sim::EndReason r) {
  switch (r) {
    case sim::EndReason::Elimination: return "elimination";
    case sim::EndReason::Capture: return "capture";
    case sim::EndReason::TimeLimit: return "time limit";
    default: return "not finished";
  }
}

nlohmann::ordered_json metrics_json(const sim::EpisodeMetrics& m) {
  return {{"outcome", outcome_name(m.outcome)}, {"average_reward", m.average_reward},
          {"preservation", m.preservation},     {"captured", m.captured},
          {"kills", m.kills},                   {"losses", m.losses},
          {"shots", m.shots},                   {"hits", m.hits},
          {"failed_attacks", m.failed_attacks}, {"detections", m.detections},
          {"length", m.length},                 {"end_reason", end_reason_text(m.end_reason)}};
}

void run_info(const ReplayOptions& o) {
  const sim::Recording r = load(o.file);
  const sim::RecordingHeader& h = r.header;
  const size_t frames = r.frames.size();
  const int last_step = r.frames.empty() ? 0 : r.frames.back().step;
  const char* ended = r.terminated ? "terminated" : r.truncated ? "truncated" : "cut short";
  if (o.json) {
    nlohmann::ordered_json j = {
        {"file", o.file},
        {"format_version", h.format_version},
        {"skyisle_version", h.skyisle_version},
        {"scenario", h.scenario.name},
        {"team_size", {h.team_size[0], h.team_size[1]}},
        {"seed", h.seed},
        {"red_policy", h.red_policy},
        {"blue_policy", h.blue_policy},
        {"frames", frames},
        {"last_step", last_step},
        {"terminated", r.terminated},
        {"truncated", r.truncated},
        {"red", metrics_json(r.metrics[0])},
        {"blue", metrics_json(r.metrics[1])}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%s\n", o.file.c_str());
  std::printf("  format version %u, written by skyisle %s\n", h.format_version,
              h.skyisle_version.c_str());
  std::printf("  scenario: %s (map %g x %g, max_steps %d)\n", h.scenario.name.c_str(),
              h.scenario.map_size.x, h.scenario.map_size.y, h.scenario.max_steps);
  std::printf("  teams: red %d (%s) vs blue %d (%s)\n", h.team_size[0], h.red_policy.c_str(),
              h.team_size[1], h.blue_policy.c_str());
  std::printf("  seed: %llu\n", static_cast<unsigned long long>(h.seed));
  std::printf("  frames: %zu (steps 0..%d), episode %s (%s)\n", frames, last_step, ended,
              end_reason_text(r.metrics[0].end_reason));
  for (int t = 0; t < 2; ++t) {
    const sim::EpisodeMetrics& m = r.metrics[t];
    std::printf(
        "  %-4s %-4s avg_reward %.3f preservation %.3f kills %d losses %d shots %d hits %d "
        "failed_attacks %d detections %d captured %s\n",
        sim::team_name(t), outcome_name(m.outcome), m.average_reward, m.preservation,
        m.kills, m.losses, m.shots, m.hits, m.failed_attacks, m.detections,
        m.captured ? "yes" : "no");
  }
}

void run_verify(const ReplayOptions& o, CommandResult& result) {
  const sim::Recording r = load(o.file);
  const std::string mismatch = sim::verify_recording(r);
  if (!mismatch.empty()) throw CliError(o.file + ": re-simulation differs: " + mismatch);
  std::printf("%s: verified %zu frames\n", o.file.c_str(), r.frames.size());
  result.exit_code = 0;
}

// OUT.tmp then rename (sim/io/atomic_file.h): a failed export never leaves a half-written OUT.
void write_atomically(const std::string& path, const std::string& text) {
  try {
    sim::write_file_atomic(path, text);
  } catch (const sim::FileError& e) {
    throw CliError(e.what());
  }
}

void run_export(const ReplayOptions& o) {
  const sim::Recording r = load(o.file);
  const std::string text = o.format == "csv" ? sim::recording_to_csv(r) : sim::recording_to_json(r);
  if (o.out.empty() || o.out == "-") {
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size())
      throw CliError("stdout: write failed");
    return;
  }
  write_atomically(o.out, text);
}

}  // namespace

void add_replay_command(CLI::App& app, CommandResult& result) {
  auto opts = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay", "inspect, verify and export .skyrep replays");
  cmd->footer("Example: skyisle replay info battle.skyrep --json\n"
              "         skyisle replay verify battle.skyrep\n"
              "         skyisle replay export battle.skyrep --format csv --out battle.csv");
  cmd->require_subcommand(1);

  CLI::App* info = cmd->add_subcommand("info", "print the header, outcome and metrics per team");
  info->add_option("file", opts->file, ".skyrep file")->required();
  info->footer("Example: skyisle replay info battle.skyrep --json");
  info->add_flag("--json", opts->json, "print JSON instead of text");
  info->callback([opts] { run_info(*opts); });

  CLI::App* verify = cmd->add_subcommand(
      "verify", "re-simulate from the embedded scenario, seed and recorded actions; compare every frame");
  verify->footer("Example: skyisle replay verify tests/data/replays/mid_battle_7v7.skyrep");
  verify->add_option("file", opts->file, ".skyrep file")->required();
  verify->callback([opts, &result] { run_verify(*opts, result); });

  CLI::App* exp = cmd->add_subcommand("export", "export the replay as JSON or CSV (one row per uav per frame)");
  exp->footer("Example: skyisle replay export battle.skyrep --format csv --out battle.csv");
  exp->add_option("file", opts->file, ".skyrep file")->required();
  exp->add_option("--format", opts->format, "json or csv")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  exp->add_option("--out", opts->out, "output file (default: stdout), written atomically");
  exp->callback([opts] { run_export(*opts); });
}

}  // namespace skyisle::app
