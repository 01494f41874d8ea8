// app/battle_output.cpp — see battle_output.h.
#include "app/battle_output.h"

#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "rl/trainer.h"
#include "sim/io/atomic_file.h"

namespace skyisle::app {
namespace fs = std::filesystem;

const char* battle_end_name(sim::EndReason r) {
  return r == sim::EndReason::None ? "running" : sim::end_reason_name(r);
}

const char* winner_name(int winner) { return winner == 0 || winner == 1 ? sim::team_name(winner) : "draw"; }

namespace {
bool is_file_arg(const std::string& arg) {
  const std::string ext = ".skyrep";
  return arg.size() > ext.size() && arg.compare(arg.size() - ext.size(), ext.size(), ext) == 0;
}
}  // namespace

std::string numbered_path(const std::string& base, int episode) {
  char num[24];
  std::snprintf(num, sizeof num, "_%04d", episode);
  std::string stem = base, ext;
  const auto dot = base.rfind('.');
  if (dot != std::string::npos && base.find('/', dot) == std::string::npos) {
    stem = base.substr(0, dot);
    ext = base.substr(dot);
  }
  return stem + num + ext;
}

std::string record_path(const std::string& arg, int episode, int episodes) {
  if (!is_file_arg(arg)) return numbered_path((fs::path(arg) / "battle.skyrep").string(), episode);
  return episodes == 1 ? arg : numbered_path(arg, episode);
}

void prepare_record(const std::string& arg) {
  const fs::path dir = is_file_arg(arg) ? fs::path(arg).parent_path() : fs::path(arg);
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw CliError("--record: " + dir.string() + ": cannot create the replay folder");
}

nlohmann::ordered_json metrics_json(const sim::EpisodeMetrics& m) {
  return {{"average_reward", m.average_reward}, {"preservation", m.preservation},
          {"outcome", outcome_name(m.outcome)}, {"captured", m.captured},
          {"kills", m.kills}, {"losses", m.losses}, {"shots", m.shots}, {"hits", m.hits},
          {"failed_attacks", m.failed_attacks}, {"detections", m.detections},
          {"length", m.length}};
}

nlohmann::ordered_json episode_json(int episode, const sim::EpisodeResult& r, const std::string& record) {
  nlohmann::ordered_json j = {{"episode", episode},
                              {"seed", r.seeds.arena},
                              {"winner", winner_name(r.winner)},
                              {"end", battle_end_name(r.metrics[0].end_reason)},
                              {"length", r.metrics[0].length},
                              {"red", metrics_json(r.metrics[0])},
                              {"blue", metrics_json(r.metrics[1])}};
  if (!record.empty()) j["record"] = record;
  return j;
}

void write_json_output(const std::string& out, const nlohmann::ordered_json& j, const char* option) {
  const std::string text = j.dump(2) + "\n";
  if (out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  try {
    sim::write_file_atomic(out, text);
  } catch (const std::exception& e) {
    throw CliError(std::string(option) + ": " + out + ": cannot write: " + e.what());
  }
}

}  // namespace skyisle::app
