// app/cmd_policy.cpp — trained policies as files.
// `skyisle policy act CHECKPOINT --agent red/K --obs FILE`: the actor's outputs
// for given observation vectors, per head, as JSON — for inspection and for
// checking a checkpoint against other frameworks (the same safetensors opened in
// PyTorch must give the same numbers). FILE: JSON (an array of vectors, or
// {"obs": [...]}) or CSV (one vector per line). Rows count from 0 everywhere,
// in the output's "row" and in error messages; values must be finite.
// `skyisle policy export CHECKPOINT --out FILE.safetensors`: the red actors and
// the metadata to fly them (rl/checkpoint.h), accepted wherever a checkpoint is.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "rl/checkpoint.h"
#include "rl/gumbel_softmax.h"

namespace skyisle::app {
namespace {

struct PolicyActArgs {
  std::string checkpoint, agent, obs_file;
};

struct PolicyExportArgs {
  std::string checkpoint, out;
};

std::vector<std::vector<float>> read_obs(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CliError(path + ": cannot open observation file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::vector<float>> rows;
  size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (text[first] == '[' || text[first] == '{')) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // syntax, or a number beyond double (1e999)
      throw CliError(path + ": not valid JSON: " + e.what());
    }
    if (j.is_object()) {
      if (!j.contains("obs")) throw CliError(path + ": JSON object without an \"obs\" field");
      j = j["obs"];
    }
    if (!j.is_array() || j.empty()) throw CliError(path + ": expected an array of observation vectors");
    if (j[0].is_number()) j = nlohmann::json::array({j});
    for (size_t r = 0; r < j.size(); ++r) {
      if (!j[r].is_array()) throw CliError(path + ": obs[" + std::to_string(r) + "] is not an array");
      std::vector<float> v;
      for (size_t c = 0; c < j[r].size(); ++c) {
        if (!j[r][c].is_number())
          throw CliError(path + ": row " + std::to_string(r) + ", column " + std::to_string(c) + " (obs[" +
                         std::to_string(r) + "][" + std::to_string(c) + "]) is not a number");
        const double x = j[r][c].get<double>();
        if (!std::isfinite(x) || !std::isfinite(float(x)))
          throw CliError(path + ": row " + std::to_string(r) + ", column " + std::to_string(c) + " (obs[" +
                         std::to_string(r) + "][" + std::to_string(c) + "]): " + j[r][c].dump() +
                         " is not a finite number (as float32)");
        v.push_back(float(x));
      }
      rows.push_back(std::move(v));
    }
    return rows;
  }
  std::istringstream lines(text);
  std::string line;
  int ln = 0;
  while (std::getline(lines, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ": row " + std::to_string(rows.size()) + " (line " + std::to_string(ln) + ")";
    std::vector<float> v;
    std::stringstream ls(line);
    std::string cell;
    int col = 0;
    while (std::getline(ls, cell, ',')) {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(cell.c_str(), &end);
      while (end && (*end == ' ' || *end == '\r' || *end == '\t')) ++end;
      if (end == cell.c_str() || (end && *end != '\0'))
        throw CliError(where + ", column " + std::to_string(col) + ": '" + cell + "' is not a number");
      if (!std::isfinite(x) || !std::isfinite(float(x)))
        throw CliError(where + ", column " + std::to_string(col) + ": '" + cell +
                       "' is not a finite number (as float32)");
      v.push_back(float(x));
      ++col;
    }
    rows.push_back(std::move(v));
  }
  if (rows.empty()) throw CliError(path + ": no observation rows");
  return rows;
}

void run_policy_act(const PolicyActArgs& a) {
  auto slash = a.agent.find('/');
  std::string side = slash == std::string::npos ? "" : a.agent.substr(0, slash);
  int unit = -1;
  try {
    if (slash != std::string::npos) unit = std::stoi(a.agent.substr(slash + 1));
  } catch (const std::exception&) {
  }
  if ((side != "red" && side != "blue") || unit < 0)
    throw CliError("--agent: expected red/K or blue/K, got '" + a.agent + "'", 2);
  rl::LoadedPolicy lp;
  try {
    lp = rl::load_policy(a.checkpoint, side, 1);
  } catch (const rl::CheckpointError& e) {
    throw CliError(std::string("--agent ") + a.agent + ": " + e.what());
  }
  if (unit >= lp.nets->num_agents())
    throw CliError("--agent: " + a.agent + " does not exist; the checkpoint's " + side + " side has units 0.." +
                   std::to_string(lp.nets->num_agents() - 1), 2);
  const rl::AgentSpec& spec = lp.spec.agents[size_t(unit)];
  const rl::HeadLayout& h = lp.spec.heads[size_t(unit)];
  auto rows = read_obs(a.obs_file);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (size_t r = 0; r < rows.size(); ++r) {
    if (int(rows[r].size()) != spec.obs_dim)
      throw CliError(a.obs_file + ": row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) +
                     " values; " + a.agent + " (" + (lp.spec.types[size_t(unit)] == sim::UavType::Fighter ? "fighter" : "recon") +
                     ") observes " + std::to_string(spec.obs_dim) +
                     (lp.spec.expert.empty()
                          ? std::string()
                          : " (residual actors: the unit's observation, then the " + lp.spec.expert + " expert's " +
                                std::to_string(spec.action_dim()) + "-float action vector)"));
    const float* raw = lp.nets->actor_forward(unit, rows[r].data(), 1);
    nlohmann::ordered_json o;
    o["row"] = r;
    o["raw"] = std::vector<float>(raw, raw + spec.action_dim());
    o["roll_rate"] = std::tanh(raw[0]);
    o["thrust"] = std::tanh(raw[1]);
    const char* names[3] = {"radar", "jammer", "attack"};
    const rl::HeadBlock* blocks[3] = {&h.radar, &h.jammer, &h.attack};
    for (int k = 0; k < 3; ++k) {
      if (blocks[k]->size <= 0) continue;
      std::vector<float> p(size_t(blocks[k]->size));
      rl::softmax_rows(raw + blocks[k]->offset, 1, blocks[k]->size, blocks[k]->size, 1.0f, p.data(), blocks[k]->size);
      o[names[k]] = {{"choice", rl::argmax(raw + blocks[k]->offset, blocks[k]->size)}, {"probabilities", p}};
    }
    out.push_back(o);
  }
  std::printf("%s\n", out.dump(2).c_str());
}

void run_policy_export(const PolicyExportArgs& a) {
  try {
    rl::export_policy(a.checkpoint, a.out);
  } catch (const rl::CheckpointError& e) {
    throw CliError(e.what());
  }
  std::error_code ec;
  std::printf("wrote %s (%llu bytes): red actors of %s\n", a.out.c_str(),
              (unsigned long long)std::filesystem::file_size(a.out, ec), rl::resolve_checkpoint_path(a.checkpoint).c_str());
}

}  // namespace

void add_policy_command(CLI::App& app, CommandResult&) {
  auto a = std::make_shared<PolicyActArgs>();
  CLI::App* p = app.add_subcommand("policy", "Inspect trained policies");
  p->require_subcommand(1);
  p->footer("Example: skyisle policy export runs/r1 --out my_policy.safetensors; skyisle policy act my_policy.safetensors --agent red/0 --obs obs.csv");
  CLI::App* c = p->add_subcommand("act", "Print an actor's outputs per head for observation vectors");
  c->add_option("checkpoint", a->checkpoint, "Checkpoint (.safetensors) or run folder")->required();
  c->add_option("--agent", a->agent, "red/K or blue/K")->required();
  c->add_option("--obs", a->obs_file, "JSON or CSV file of observation vectors")->required();
  c->footer("Example: skyisle policy act runs/r1 --agent red/0 --obs obs.csv");
  c->callback([a] { run_policy_act(*a); });
  auto e = std::make_shared<PolicyExportArgs>();
  CLI::App* x = p->add_subcommand(
      "export", "Write a checkpoint's red actors and the metadata to fly them (scenario, team spec, config) "
                "as a small policy file that eval, simulate and policy act accept");
  x->add_option("checkpoint", e->checkpoint, "Checkpoint (.safetensors) or run folder")->required();
  x->add_option("--out", e->out, "Output policy file (.safetensors), written atomically")->required();
  x->footer("Example: skyisle policy export runs/r1 --out assets/policies/5v5_rectangle.safetensors");
  x->callback([e] { run_policy_export(*e); });
}

}  // namespace skyisle::app
