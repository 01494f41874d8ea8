// rl/checkpoint.cpp — see checkpoint.h.
#include "rl/checkpoint.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace skyisle::rl {
namespace fs = std::filesystem;

namespace {

const char* type_name(sim::UavType t) { return t == sim::UavType::Fighter ? "fighter" : "recon"; }

void add_mlp(SafetensorsWriter& w, const std::string& prefix, const Mlp& m) {
  for (const auto& t : m.tensors()) {
    std::vector<int64_t> shape(t.shape.begin(), t.shape.end());
    w.add_f32(prefix + "." + t.name, shape, m.params() + t.offset);
  }
}

void read_mlp(const SafetensorsFile& f, const std::string& prefix, Mlp& m) {
  for (const auto& t : m.tensors()) {
    std::vector<int64_t> shape(t.shape.begin(), t.shape.end());
    f.read_f32(prefix + "." + t.name, shape, m.params() + t.offset);
  }
}

void add_adam(SafetensorsWriter& w, const std::string& prefix, const Adam& a) {
  w.add_f32(prefix + ".m", {int64_t(a.size())}, a.m());
  w.add_f32(prefix + ".v", {int64_t(a.size())}, a.v());
  int64_t t = a.t();
  w.add_i64(prefix + ".t", {1}, &t);
}

void read_adam(const SafetensorsFile& f, const std::string& prefix, Adam& a) {
  f.read_f32(prefix + ".m", {int64_t(a.size())}, a.m());
  f.read_f32(prefix + ".v", {int64_t(a.size())}, a.v());
  int64_t t = 0;
  f.read_i64(prefix + ".t", {1}, &t);
  a.set_t(t);
}

}  // namespace

std::string team_spec_to_json(const TeamSpec& s) {
  nlohmann::ordered_json j;
  j["team"] = s.team;
  j["action_layout"] = {{"continuous", s.action_layout.continuous},
                        {"radar", s.action_layout.radar_choices},
                        {"jammer", s.action_layout.jammer_choices},
                        {"attack", s.action_layout.attack_choices}};
  auto units = nlohmann::ordered_json::array();
  for (size_t u = 0; u < s.agents.size(); ++u)
    units.push_back({{"type", type_name(s.types[u])}, {"obs", s.agents[u].obs_dim},
                     {"actions", s.agents[u].action_dim()}});
  j["units"] = units;
  return j.dump();
}

TeamSpec team_spec_from_json(const std::string& text, const std::string& source) {
  TeamSpec s;
  try {
    auto j = nlohmann::json::parse(text);
    s.team = j.at("team").get<int>();
    const auto& al = j.at("action_layout");
    s.action_layout.continuous = al.at("continuous").get<int>();
    s.action_layout.radar_choices = al.at("radar").get<int>();
    s.action_layout.jammer_choices = al.at("jammer").get<int>();
    s.action_layout.attack_choices = al.at("attack").get<int>();
    for (const auto& u : j.at("units")) {
      std::string t = u.at("type").get<std::string>();
      if (t != "fighter" && t != "recon") throw std::runtime_error("unit type '" + t + "'");
      sim::UavType type = t == "fighter" ? sim::UavType::Fighter : sim::UavType::Recon;
      HeadLayout h = make_head_layout(s.action_layout, type);
      AgentSpec a;
      a.obs_dim = u.at("obs").get<int>();
      a.continuous = h.continuous;
      for (int d = 0; d < h.num_discrete; ++d) a.discrete_heads.push_back(h.discrete[size_t(d)].size);
      if (a.obs_dim <= 0 || a.action_dim() != u.at("actions").get<int>())
        throw std::runtime_error("inconsistent unit sizes");
      s.types.push_back(type);
      s.heads.push_back(h);
      s.agents.push_back(a);
    }
    if (s.agents.empty()) throw std::runtime_error("no units");
  } catch (const std::exception& e) {
    throw CheckpointError(source + ": metadata team spec is invalid: " + e.what());
  }
  return s;
}

void check_team_compatible(const TeamSpec& c, const TeamSpec& e, const std::string& source,
                           const std::string& what) {
  if (c.agents.size() != e.agents.size())
    throw CheckpointError(source + ": checkpoint has " + std::to_string(c.agents.size()) +
                          " units, " + what + " has " + std::to_string(e.agents.size()));
  for (size_t u = 0; u < c.agents.size(); ++u) {
    if (c.types[u] != e.types[u])
      throw CheckpointError(source + ": unit " + std::to_string(u) + " is a " + type_name(c.types[u]) +
                            " in the checkpoint but a " + type_name(e.types[u]) + " in " + what);
    if (c.agents[u].obs_dim != e.agents[u].obs_dim)
      throw CheckpointError(source + ": observation size of unit " + std::to_string(u) + " is " +
                            std::to_string(c.agents[u].obs_dim) + " in the checkpoint but " +
                            std::to_string(e.agents[u].obs_dim) + " in " + what);
    if (c.agents[u].action_dim() != e.agents[u].action_dim())
      throw CheckpointError(source + ": action size of unit " + std::to_string(u) + " is " +
                            std::to_string(c.agents[u].action_dim()) + " in the checkpoint but " +
                            std::to_string(e.agents[u].action_dim()) + " in " + what);
  }
}

void add_team_tensors(SafetensorsWriter& w, const std::string& side, const Maddpg& m,
                      bool training_state) {
  for (int i = 0; i < m.num_agents(); ++i) {
    const std::string p = side + ".agent" + std::to_string(i);
    const AgentNets& n = m.nets(i);
    add_mlp(w, p + ".actor", n.actor);
    add_mlp(w, p + ".critic", n.critic);
    if (!training_state) continue;
    add_mlp(w, p + ".target_actor", n.target_actor);
    add_mlp(w, p + ".target_critic", n.target_critic);
    add_adam(w, p + ".actor_opt", n.actor_opt);
    add_adam(w, p + ".critic_opt", n.critic_opt);
    uint64_t rng[2] = {n.rng.state(), n.rng.increment()};
    w.add_u64(p + ".rng", {2}, rng);
  }
  int64_t u = m.updates();
  w.add_i64(side + ".updates", {1}, &u);
}

void read_team_tensors(const SafetensorsFile& f, const std::string& side, Maddpg& m,
                       bool training_state) {
  for (int i = 0; i < m.num_agents(); ++i) {
    const std::string p = side + ".agent" + std::to_string(i);
    AgentNets& n = m.nets(i);
    read_mlp(f, p + ".actor", n.actor);
    read_mlp(f, p + ".critic", n.critic);
    if (!training_state) continue;
    read_mlp(f, p + ".target_actor", n.target_actor);
    read_mlp(f, p + ".target_critic", n.target_critic);
    read_adam(f, p + ".actor_opt", n.actor_opt);
    read_adam(f, p + ".critic_opt", n.critic_opt);
    uint64_t rng[2];
    f.read_u64(p + ".rng", {2}, rng);
    n.rng.set_raw(rng[0], rng[1]);
  }
  int64_t u = 0;
  f.read_i64(side + ".updates", {1}, &u);
  m.set_updates(u);
}

std::string resolve_checkpoint_path(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  if (!fs::is_directory(p, ec)) return path;
  fs::path dir = fs::exists(p / "checkpoints" / "latest", ec) ? p / "checkpoints" : p;
  std::ifstream in(dir / "latest");
  std::string name;
  if (!in || !std::getline(in, name) || name.empty())
    throw CheckpointError(path + ": is a directory without a checkpoints/latest pointer");
  return (dir / name).string();
}

LoadedPolicy load_policy(const std::string& path_in, const std::string& side, int max_batch) {
  LoadedPolicy lp;
  lp.path = resolve_checkpoint_path(path_in);
  SafetensorsFile f;
  try {
    f = SafetensorsFile::read(lp.path);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
  auto meta = [&](const std::string& k) -> const std::string& {
    try {
      return f.metadata_value(k);
    } catch (const SafetensorsError& e) {
      throw CheckpointError(std::string(e.what()) + " (not a skyisle checkpoint?)");
    }
  };
  if (meta("format") != "skyisle.checkpoint")
    throw CheckpointError(lp.path + ": metadata format is '" + meta("format") +
                          "', expected skyisle.checkpoint");
  if (meta("version") != "1")
    throw CheckpointError(lp.path + ": unsupported checkpoint version " + meta("version"));
  lp.spec = team_spec_from_json(meta(side + ".spec"), lp.path);
  try {
    lp.config = config_from_json(meta("config"), lp.path + " (metadata config)");
  } catch (const ConfigError& e) {
    throw CheckpointError(e.what());
  }
  if (f.metadata().count("episode")) lp.episode = std::stoll(f.metadata().at("episode"));
  MaddpgConfig mc;
  mc.hidden = lp.config.hidden;
  mc.max_batch = max_batch;
  lp.nets = std::make_unique<Maddpg>(lp.spec.agents, mc, nullptr);
  try {
    read_team_tensors(f, side, *lp.nets, false);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
  return lp;
}

}  // namespace skyisle::rl
