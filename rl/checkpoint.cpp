// rl/checkpoint.cpp — see checkpoint.h.
#include "rl/checkpoint.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <type_traits>
#include <variant>

#include "rl/network_config.h"
#include "sim/policy/policy.h"

namespace skyisle::rl {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxUnitsPerTeam = 1024;     // the largest shipped scenario has 50
constexpr int kMaxObsDim = 1 << 20;
constexpr int kMaxHidden = 1 << 14;
constexpr double kMaxInferenceBytes = 8.0 * 1024 * 1024 * 1024;

const char* type_name(sim::UavType t) { return t == sim::UavType::Fighter ? "fighter" : "recon"; }

// The parts of one agent in a checkpoint, in file order; every tensor is named
// "{side}.agent{i}.{part}..." (rl/checkpoint.h). A network part stands for its
// tensors() ("{part}.layer0.weight", "{part}.self.bias", ...), an optimiser part
// for ".m" and ".v" (F32 [n]) and ".t" (I64 [1]), the rng for U64 [2] (state,
// increment). `needs`: the least TeamContents that hold the part.
struct AgentPart {
  const char* name;
  TeamContents needs;
  std::variant<std::unique_ptr<Network> AgentNets::*, Adam AgentNets::*, sim::Rng AgentNets::*> member;
};
const AgentPart kAgentParts[] = {
    {"actor", TeamContents::Actors, &AgentNets::actor},
    {"critic", TeamContents::Networks, &AgentNets::critic},
    {"target_actor", TeamContents::TrainingState, &AgentNets::target_actor},
    {"target_critic", TeamContents::TrainingState, &AgentNets::target_critic},
    {"actor_opt", TeamContents::TrainingState, &AgentNets::actor_opt},
    {"critic_opt", TeamContents::TrainingState, &AgentNets::critic_opt},
    {"rng", TeamContents::TrainingState, &AgentNets::rng},
};

// Calls io(name, dtype, shape, data, nbytes) for every tensor of the team that
// `what` holds, in file order: each agent's parts, then "{side}.updates" (I64 [1],
// with the critics). Saving passes a const Maddpg; loading a mutable one, and the
// values that live outside a buffer (Adam step, rng, update count) are staged in
// a local that io() fills and then stored back.
template <class M, class IO>
void for_each_team_tensor(M& m, const std::string& side, TeamContents what, IO&& io) {
  constexpr bool loading = !std::is_const_v<M>;
  for (int i = 0; i < m.num_agents(); ++i) {
    auto& nets = m.nets(i);
    for (const AgentPart& part : kAgentParts) {
      if (what < part.needs) continue;
      const std::string p = side + ".agent" + std::to_string(i) + "." + part.name;
      std::visit(
          [&](auto member) {
            auto& x = nets.*member;
            using X = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<X, std::unique_ptr<Network>>) {
              for (const MlpTensor& t : x->tensors())
                io(p + "." + t.name, DType::F32, std::vector<int64_t>(t.shape.begin(), t.shape.end()),
                   x->params() + t.offset, t.size * sizeof(float));
            } else if constexpr (std::is_same_v<X, Adam>) {
              io(p + ".m", DType::F32, std::vector<int64_t>{int64_t(x.size())}, x.m(), x.size() * sizeof(float));
              io(p + ".v", DType::F32, std::vector<int64_t>{int64_t(x.size())}, x.v(), x.size() * sizeof(float));
              int64_t t = x.t();
              io(p + ".t", DType::I64, std::vector<int64_t>{1}, &t, sizeof t);
              if constexpr (loading) x.set_t(t);
            } else {
              uint64_t raw[2] = {x.state(), x.increment()};
              io(p, DType::U64, std::vector<int64_t>{2}, raw, sizeof raw);
              if constexpr (loading) x.set_raw(raw[0], raw[1]);
            }
          },
          part.member);
    }
  }
  if (what >= TeamContents::Networks) {
    int64_t u = m.updates();
    io(side + ".updates", DType::I64, std::vector<int64_t>{1}, &u, sizeof u);
    if constexpr (loading) m.set_updates(u);
  }
}

// Refuses, before anything is allocated, metadata whose sizes exceed the limits
// or disagree with the tensors actually stored (the file was read whole, so the
// tensors present bound what the networks may allocate).
void check_sizes_against_tensors(const SafetensorsFile& f, const std::string& side, const TeamSpec& spec,
                                 int hidden, int max_batch, bool with_critics, int critic_obs) {
  const std::string& src = f.source();
  const std::string key = side + ".spec";
  if (int(spec.agents.size()) > kMaxUnitsPerTeam)
    throw CheckpointError(src + ": metadata key '" + key + "': " + std::to_string(spec.agents.size()) +
                          " units, at most " + std::to_string(kMaxUnitsPerTeam) + " per team");
  if (hidden < 1 || hidden > kMaxHidden)
    throw CheckpointError(src + ": metadata key 'config': hidden " + std::to_string(hidden) +
                          " outside [1, " + std::to_string(kMaxHidden) + "]");
  int64_t total_obs = 0, total_act = 0;
  for (size_t u = 0; u < spec.agents.size(); ++u) {
    const AgentSpec& a = spec.agents[u];
    if (a.obs_dim > kMaxObsDim || a.action_dim() > kMaxObsDim)
      throw CheckpointError(src + ": metadata key '" + key + "': unit " + std::to_string(u) + " observation size " +
                            std::to_string(a.obs_dim) + " outside [1, " + std::to_string(kMaxObsDim) + "]");
    total_obs += a.obs_dim;
    total_act += a.action_dim();
  }
  const int64_t H = hidden, D = total_obs + critic_obs + total_act;
  auto expect = [&](const std::string& name, std::vector<int64_t> shape) {
    if (!f.contains(name))
      throw CheckpointError(src + ": tensor '" + name + "' missing (metadata key '" + key + "' or 'config' hidden " +
                            std::to_string(hidden) + " promises it)");
    const TensorInfo& t = f.info(name);
    if (t.shape != shape) {
      auto str = [](const std::vector<int64_t>& v) {
        std::string r = "[";
        for (size_t i = 0; i < v.size(); ++i) {
          if (i) r += ',';
          r += std::to_string(v[i]);
        }
        return r + "]";
      };
      throw CheckpointError(src + ": tensor '" + name + "' has shape " + str(t.shape) + " but metadata key '" + key +
                            "' and 'config' hidden " + std::to_string(hidden) + " need " + str(shape));
    }
  };
  for (size_t u = 0; u < spec.agents.size(); ++u) {
    const std::string p = side + ".agent" + std::to_string(u);
    const int64_t O = spec.agents[u].obs_dim, A = spec.agents[u].action_dim();
    expect(p + ".actor.layer0.weight", {H, O});
    expect(p + ".actor.layer2.weight", {A, H});
    if (with_critics) expect(p + ".critic.layer0.weight", {H, D});
  }
  // What the inference networks allocate (parameters, targets, Adam moments and
  // gradients of actors and critics, plus batch workspaces), before allocating it.
  const double n = double(spec.agents.size()), B = double(std::max(max_batch, 1));
  const double actor = double(total_obs + total_act) / n * double(H) + double(H * H);
  const double critic = double(D) * double(H) + double(H * H) + double(H);
  const double bytes = 4.0 * n * (6.0 * (actor + critic) + B * (double(D) + 4.0 * double(H)));
  if (bytes > kMaxInferenceBytes)
    throw CheckpointError(src + ": metadata keys '" + key + "' and 'config' describe networks of about " +
                          std::to_string(int64_t(bytes / (1024.0 * 1024.0))) + " MiB, more than the " +
                          std::to_string(int64_t(kMaxInferenceBytes / (1024.0 * 1024.0))) + " MiB limit");
}

}  // namespace

std::string team_spec_to_json(const TeamSpec& s, bool with_slots) {
  nlohmann::ordered_json j;
  j["team"] = s.team;
  j["action_layout"] = {{"continuous", s.action_layout.continuous},
                        {"radar", s.action_layout.radar_choices},
                        {"jammer", s.action_layout.jammer_choices},
                        {"attack", s.action_layout.attack_choices}};
  auto units = nlohmann::ordered_json::array();
  for (size_t u = 0; u < s.agents.size(); ++u)
  {
    nlohmann::ordered_json unit = {{"type", type_name(s.types[u])}, {"obs", s.agents[u].obs_dim},
                                   {"actions", s.agents[u].action_dim()}};
    if (with_slots) {
      // Entity networks rebuild each unit's slot structure from these.
      const EntitySlots& l = s.slots.at(u);
      unit["slots"] = {l.own,     l.own_size,     l.friends,   l.friend_stride,  l.friend_count, l.enemies,
                       l.enemy_stride, l.enemy_count, l.objective, l.objective_size, l.size};
    }
    units.push_back(unit);
  }
  j["units"] = units;
  if (!s.expert.empty()) j["expert"] = s.expert;  // residual actors only: older files stay as they were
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
      if (u.contains("slots")) {
        const std::vector<int> v = u.at("slots").get<std::vector<int>>();
        if (v.size() != 11) throw std::runtime_error("unit slots need 11 numbers");
        EntitySlots l{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10]};
        if (l.size != a.obs_dim || l.own != 0 || l.own_size < 1 || l.friends != l.own + l.own_size ||
            l.friend_stride < 1 || l.friend_count < 0 || l.friend_count > kMaxUnitsPerTeam ||
            l.enemies != l.friends + l.friend_stride * l.friend_count || l.enemy_stride < 1 || l.enemy_count < 1 ||
            l.enemy_count > kMaxUnitsPerTeam || l.objective != l.enemies + l.enemy_stride * l.enemy_count ||
            l.size != l.objective + l.objective_size)
          throw std::runtime_error("unit slots do not add up to its observation size");
        s.slots.push_back(l);
      }
      s.types.push_back(type);
      s.heads.push_back(h);
      s.agents.push_back(a);
    }
    if (s.agents.empty()) throw std::runtime_error("no units");
    if (!s.slots.empty() && s.slots.size() != s.agents.size()) throw std::runtime_error("slots for some units only");
    if (j.contains("expert")) {
      s.expert = j.at("expert").get<std::string>();
      if (!sim::make_policy(s.expert)) throw std::runtime_error("unknown expert policy '" + s.expert + "'");
      for (const AgentSpec& a : s.agents)
        if (a.obs_dim <= a.action_dim()) throw std::runtime_error("observation too small for the expert's actions");
    }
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

void add_team_tensors(SafetensorsWriter& w, const std::string& side, const Maddpg& m, TeamContents what) {
  for_each_team_tensor(m, side, what,
                       [&](const std::string& name, DType dtype, const std::vector<int64_t>& shape, const void* data,
                           size_t nbytes) { w.add(name, dtype, shape, data, nbytes); });
}

void read_team_tensors(const SafetensorsFile& f, const std::string& side, Maddpg& m, TeamContents what) {
  for_each_team_tensor(m, side, what,
                       [&](const std::string& name, DType dtype, const std::vector<int64_t>& shape, void* data,
                           size_t nbytes) { f.read_into(name, dtype, shape, data, nbytes); });
}

void add_team_tensors(SafetensorsWriter& w, const std::string& side, const Maddpg& m, bool training_state) {
  add_team_tensors(w, side, m, training_state ? TeamContents::TrainingState : TeamContents::Networks);
}

void read_team_tensors(const SafetensorsFile& f, const std::string& side, Maddpg& m, bool training_state) {
  read_team_tensors(f, side, m, training_state ? TeamContents::TrainingState : TeamContents::Networks);
}

void export_policy(const std::string& checkpoint, const std::string& out) {
  LoadedPolicy lp = load_policy(checkpoint, "red", 1);
  SafetensorsFile f;
  try {
    f = SafetensorsFile::read(lp.path);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
  SafetensorsWriter w;
  w.set_metadata("format", kCheckpointFormat);
  w.set_metadata("version", kCheckpointVersion);
  w.set_metadata("contents", "actors");
  w.set_metadata("source", lp.path);
  for (const char* k : {"config", "scenario", "episode", "env_steps", "variant", "red.spec"})
    if (f.metadata().count(k)) w.set_metadata(k, f.metadata().at(k));
  add_team_tensors(w, "red", *lp.nets, TeamContents::Actors);
  try {
    w.write(out);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
}

std::string resolve_checkpoint_path(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  if (!fs::is_directory(p, ec)) return path;
  fs::path dir = fs::is_directory(p / "checkpoints", ec) ? p / "checkpoints" : p;
  std::ifstream in(dir / "latest");
  std::string name;
  if (in && std::getline(in, name) && !name.empty()) return (dir / name).string();
  // No pointer: the newest checkpoint by name (names sort by episode).
  std::string newest;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".safetensors" && e.path().string() > newest) newest = e.path().string();
  if (newest.empty())
    throw CheckpointError(path + ": is a directory without a checkpoints/latest pointer or any .safetensors file");
  return newest;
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
  if (meta("format") != kCheckpointFormat)
    throw CheckpointError(lp.path + ": metadata format is '" + meta("format") + "', expected " + kCheckpointFormat);
  if (meta("version") != kCheckpointVersion)
    throw CheckpointError(lp.path + ": unsupported checkpoint version " + meta("version"));
  if (!f.metadata().count(side + ".spec")) {
    std::string trained_blue;
    if (side == "blue" && f.metadata().count("config")) {
      try {
        trained_blue = " (trained against blue '" + config_from_json(f.metadata().at("config"), lp.path).blue + "')";
      } catch (const std::exception&) {
      }
    }
    throw CheckpointError(lp.path + ": has no trained " + side + " side: metadata key '" + side +
                          ".spec' absent" + trained_blue);
  }
  lp.spec = team_spec_from_json(meta(side + ".spec"), lp.path);
  try {
    lp.config = config_from_json(meta("config"), lp.path + " (metadata config)");
  } catch (const ConfigError& e) {
    throw CheckpointError(e.what());
  }
  if (f.metadata().count("episode")) {
    const std::string& v = f.metadata().at("episode");
    int64_t ep = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), ep);
    if (ec != std::errc() || end != v.data() + v.size() || ep < 0)
      throw CheckpointError(lp.path + ": metadata key 'episode' is '" + v.substr(0, 40) +
                            "', expected a non-negative integer");
    lp.episode = ep;
  }
  if (f.metadata().count("scenario")) lp.scenario_json = f.metadata().at("scenario");
  const bool actors_only = f.metadata().count("contents") && f.metadata().at("contents") == "actors";
  // Critics that saw the opponents (critic_opponent_obs) read a block the team
  // spec does not describe; its width is what the stored critic says.
  int critic_obs = 0;
  const std::string critic0 = side + ".agent0.critic.layer0.weight";
  if (!actors_only && lp.config.critic_opponent_obs && f.contains(critic0) && f.info(critic0).shape.size() == 2) {
    int64_t own = 0;
    for (const AgentSpec& a : lp.spec.agents) own += a.obs_dim + a.action_dim();
    const int64_t x = f.info(critic0).shape[1] - own;
    if (x < 0 || x > int64_t(kMaxUnitsPerTeam) * kMaxObsDim)
      throw CheckpointError(lp.path + ": tensor '" + critic0 + "' is " + std::to_string(f.info(critic0).shape[1]) +
                            " wide, less than the team's own observations and actions (" + std::to_string(own) + ")");
    critic_obs = int(x);
  }
  const bool entity = lp.config.arch == Architecture::Entity;
  if (entity) {
    // Entity tensors do not grow with the team: their shapes are checked as they are read.
    if (lp.spec.slots.empty())
      throw CheckpointError(lp.path + ": metadata key '" + side + ".spec' has no unit slots, which entity networks "
                            "(config arch = entity) need");
    if (int(lp.spec.agents.size()) > kMaxUnitsPerTeam)
      throw CheckpointError(lp.path + ": metadata key '" + side + ".spec': more than " +
                            std::to_string(kMaxUnitsPerTeam) + " units");
    if (lp.config.hidden < 1 || lp.config.hidden > kMaxHidden)
      throw CheckpointError(lp.path + ": metadata key 'config': hidden outside [1, " + std::to_string(kMaxHidden) + "]");
  } else {
    check_sizes_against_tensors(f, side, lp.spec, lp.config.hidden, max_batch, !actors_only, critic_obs);
  }
  if (!lp.spec.expert.empty() && !(lp.config.residual_logit > 0))
    throw CheckpointError(lp.path + ": metadata config residual_logit must be > 0 for residual actors");
  const MaddpgConfig mc = maddpg_config(lp.config, max_batch, critic_obs, !lp.spec.expert.empty());
  try {
    lp.nets = std::make_unique<Maddpg>(lp.spec.agents, mc, nullptr, entity ? make_entity_team(lp.spec) : EntityTeam{});
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(lp.path + ": metadata key '" + side + ".spec' describes networks that cannot be built: " +
                          e.what());
  }
  try {
    read_team_tensors(f, side, *lp.nets, actors_only ? TeamContents::Actors : TeamContents::Networks);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
  lp.max_batch = max_batch;
  lp.actors_only = actors_only;
  return lp;
}

void fit_policy_to(LoadedPolicy& lp, const TeamSpec& env, const std::string& what) {
  if (lp.config.arch != Architecture::Entity) {
    check_team_compatible(lp.spec, env, lp.path, what);
    return;
  }
  // Entity networks: one set of tensors per unit type flies any number of units.
  Maddpg& old = *lp.nets;
  bool same = lp.spec.agents.size() == env.agents.size();
  for (size_t u = 0; same && u < env.agents.size(); ++u)
    same = lp.spec.types[u] == env.types[u] && lp.spec.agents[u].obs_dim == env.agents[u].obs_dim;
  if (same) return;
  MaddpgConfig mc = old.config();
  auto nets = std::make_unique<Maddpg>(env.agents, mc, nullptr, make_entity_team(env));
  for (const auto& group : nets->network_groups()) {  // one source per type
    const int i = group.front();
    const sim::UavType type = env.types[size_t(i)];
    const std::string kind = type_name(type);
    int from = -1;
    for (int j = 0; j < old.num_agents() && from < 0; ++j)
      if (lp.spec.types[size_t(j)] == type) from = j;
    if (from < 0) throw CheckpointError(lp.path + ": has no " + kind + " networks, but " + what + " has " + kind + " units");
    AgentNets& dst = nets->nets(i);
    const AgentNets& src = old.nets(from);
    if (!dst.actor->same_tensors(*src.actor) || !dst.critic->same_tensors(*src.critic))
      throw CheckpointError(lp.path + ": the " + kind + " networks do not fit " + what +
                            " (its electronic-warfare frequencies or observation blocks differ)");
    dst.actor->copy_params_from(*src.actor);
    dst.critic->copy_params_from(*src.critic);
    dst.target_actor->copy_params_from(*src.actor);
    dst.target_critic->copy_params_from(*src.critic);
    nets->share_from(i);
  }
  lp.nets = std::move(nets);
  lp.spec = env;
}

}  // namespace skyisle::rl
