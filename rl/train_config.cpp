// rl/train_config.cpp — the field table behind --set, JSON and validation.
#include "rl/train_config.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <variant>

namespace skyisle::rl {
namespace {

using Member = std::variant<int TrainConfig::*, int64_t TrainConfig::*, uint64_t TrainConfig::*,
                            double TrainConfig::*, std::string TrainConfig::*, Variant TrainConfig::*,
                            PriorityMode TrainConfig::*, AllocationChoice TrainConfig::*,
                            SilFilter TrainConfig::*, CheckpointBuffer TrainConfig::*, Residual TrainConfig::*,
                            Architecture TrainConfig::*>;

template <typename T>
constexpr bool is_config_enum = std::is_enum_v<T>;

struct Field {
  const char* key;
  Member member;
};

// One row per key; the order is the canonical order of config.json.
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"variant", &TrainConfig::variant},
      {"blue", &TrainConfig::blue},
      {"blue_curriculum", &TrainConfig::blue_curriculum},
      {"self_play_every", &TrainConfig::self_play_every},
      {"self_play_pool", &TrainConfig::self_play_pool},
      {"episodes", &TrainConfig::episodes},
      {"max_steps", &TrainConfig::max_steps},
      {"seed", &TrainConfig::seed},
      {"envs", &TrainConfig::envs},
      {"threads", &TrainConfig::threads},
      {"hidden", &TrainConfig::hidden},
      {"arch", &TrainConfig::arch},
      {"entity_width", &TrainConfig::entity_width},
      {"update_agents", &TrainConfig::update_agents},
      {"max_memory_gb", &TrainConfig::max_memory_gb},
      {"actor_lr", &TrainConfig::actor_lr},
      {"critic_lr", &TrainConfig::critic_lr},
      {"gamma", &TrainConfig::gamma},
      {"tau", &TrainConfig::tau},
      {"grad_clip", &TrainConfig::grad_clip},
      {"logit_reg", &TrainConfig::logit_reg},
      {"gumbel_temperature", &TrainConfig::gumbel_temperature},
      {"buffer_size", &TrainConfig::buffer_size},
      {"batch_size", &TrainConfig::batch_size},
      {"per_alpha", &TrainConfig::per_alpha},
      {"per_beta0", &TrainConfig::per_beta0},
      {"per_eps", &TrainConfig::per_eps},
      {"priority_mode", &TrainConfig::priority_mode},
      {"nstep", &TrainConfig::nstep},
      {"warmup_steps", &TrainConfig::warmup_steps},
      {"train_every", &TrainConfig::train_every},
      {"updates_per_round", &TrainConfig::updates_per_round},
      {"explore_noise", &TrainConfig::explore_noise},
      {"explore_noise_final", &TrainConfig::explore_noise_final},
      {"explore_random", &TrainConfig::explore_random},
      {"explore_discrete", &TrainConfig::explore_discrete},
      {"bc_source", &TrainConfig::bc_source},
      {"bc_episodes", &TrainConfig::bc_episodes},
      {"bc_epochs", &TrainConfig::bc_epochs},
      {"bc_batch", &TrainConfig::bc_batch},
      {"bc_lr", &TrainConfig::bc_lr},
      {"bc_min_success", &TrainConfig::bc_min_success},
      {"bc_max_steps", &TrainConfig::bc_max_steps},
      {"bc_dagger_iters", &TrainConfig::bc_dagger_iters},
      {"bc_dagger_episodes", &TrainConfig::bc_dagger_episodes},
      {"bc_dagger_expert_share", &TrainConfig::bc_dagger_expert_share},
      {"bc_checkpoint", &TrainConfig::bc_checkpoint},
      {"critic_warmup_updates", &TrainConfig::critic_warmup_updates},
      {"bc_reg_lr", &TrainConfig::bc_reg_lr},
      {"bc_reg_steps", &TrainConfig::bc_reg_steps},
      {"sil_share", &TrainConfig::sil_share},
      {"sil_filter", &TrainConfig::sil_filter},
      {"sil_capacity", &TrainConfig::sil_capacity},
      {"critic_opponent_obs", &TrainConfig::critic_opponent_obs},
      {"residual", &TrainConfig::residual},
      {"residual_logit", &TrainConfig::residual_logit},
      {"reward_allocation", &TrainConfig::reward_allocation},
      {"checkpoint_every", &TrainConfig::checkpoint_every},
      {"keep_checkpoints", &TrainConfig::keep_checkpoints},
      {"checkpoint_buffer", &TrainConfig::checkpoint_buffer},
      {"checkpoint_buffer_max_mb", &TrainConfig::checkpoint_buffer_max_mb},
  };
  return f;
}

const Field* find_field(const std::string& key) {
  for (const auto& f : fields())
    if (key == f.key) return &f;
  return nullptr;
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = int(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string unknown_key_message(const std::string& key) {
  std::string msg = "unknown config key '" + key + "'";
  auto close = close_keys(key);
  if (!close.empty()) {
    msg += " (did you mean: ";
    for (size_t i = 0; i < close.size(); ++i) msg += (i ? ", " : "") + close[i];
    msg += "?)";
  } else {
    msg += "; valid keys: ";
    const auto& keys = config_keys();
    for (size_t i = 0; i < keys.size(); ++i) msg += (i ? ", " : "") + keys[i];
  }
  return msg;
}

template <typename T>
T parse_integer(const std::string& key, const std::string& v) {
  T out{};
  const char* b = v.data();
  const char* e = v.data() + v.size();
  auto [p, ec] = std::from_chars(b, e, out);
  if (ec != std::errc() || p != e || v.empty())
    throw ConfigError("config key '" + key + "': expected an integer, got '" + v + "'");
  return out;
}

double parse_double(const std::string& key, const std::string& v) {
  // from_chars for double is available in GCC 11+; strtod keeps it portable.
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(d))
    throw ConfigError("config key '" + key + "': expected a number, got '" + v + "'");
  return d;
}

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw ConfigError("config key '" + key + "': " + what);
}

}  // namespace

template <>
std::span<const EnumName<Variant>> enum_names<Variant>() {
  static constexpr EnumName<Variant> n[] = {{Variant::Maddpg, "maddpg"},
                                            {Variant::MaddpgPer, "maddpg+per"},
                                            {Variant::MaddpgPerNstep, "maddpg+per+nstep"},
                                            {Variant::Rainbow, "rainbow"}};
  return n;
}
template <>
std::span<const EnumName<PriorityMode>> enum_names<PriorityMode>() {
  static constexpr EnumName<PriorityMode> n[] = {{PriorityMode::Mean, "mean"}, {PriorityMode::Max, "max"}};
  return n;
}
template <>
std::span<const EnumName<AllocationChoice>> enum_names<AllocationChoice>() {
  static constexpr EnumName<AllocationChoice> n[] = {{AllocationChoice::Auto, "auto"},
                                                     {AllocationChoice::Scenario, "scenario"},
                                                     {AllocationChoice::Individual, "individual"},
                                                     {AllocationChoice::Team, "team"},
                                                     {AllocationChoice::Dynamic, "dynamic"}};
  return n;
}
template <>
std::span<const EnumName<SilFilter>> enum_names<SilFilter>() {
  static constexpr EnumName<SilFilter> n[] = {{SilFilter::Win, "win"}, {SilFilter::Capture, "capture"}};
  return n;
}
template <>
std::span<const EnumName<Residual>> enum_names<Residual>() {
  // Besides none, each name is the scripted policy (sim::make_policy) the actors fly on.
  static constexpr EnumName<Residual> n[] = {{Residual::None, "none"}, {Residual::Rule, "rule"}, {Residual::RuleCapture, "rule-capture"}};
  return n;
}
template <>
std::span<const EnumName<Architecture>> enum_names<Architecture>() {
  static constexpr EnumName<Architecture> n[] = {{Architecture::Paper, "paper"}, {Architecture::Entity, "entity"}};
  return n;
}
template <>
std::span<const EnumName<CheckpointBuffer>> enum_names<CheckpointBuffer>() {
  static constexpr EnumName<CheckpointBuffer> n[] = {
      {CheckpointBuffer::Auto, "auto"}, {CheckpointBuffer::Always, "always"}, {CheckpointBuffer::Never, "never"}};
  return n;
}

bool TrainConfig::uses_per() const { return variant != Variant::Maddpg; }
bool TrainConfig::uses_nstep() const { return variant == Variant::MaddpgPerNstep || variant == Variant::Rainbow; }
bool TrainConfig::uses_bc() const { return variant == Variant::Rainbow; }

const std::vector<std::string>& config_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& f : fields()) k.emplace_back(f.key);
    return k;
  }();
  return keys;
}

std::vector<std::string> close_keys(const std::string& key) {
  std::vector<std::pair<int, std::string>> scored;
  for (const auto& k : config_keys()) {
    int d = edit_distance(key, k);
    bool sub = key.size() >= 3 && (k.find(key) != std::string::npos || key.find(k) != std::string::npos);
    if (d <= 3 || sub) scored.emplace_back(sub ? std::min(d, 1) : d, k);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& s : scored) out.push_back(s.second);
  return out;
}

void set_value(TrainConfig& c, const std::string& key, const std::string& value) {
  const Field* f = find_field(key);
  if (!f) throw ConfigError(unknown_key_message(key));
  std::visit(
      [&](auto m) {
        using T = std::remove_reference_t<decltype(c.*m)>;
        if constexpr (std::is_same_v<T, std::string>) {
          c.*m = value;
        } else if constexpr (is_config_enum<T>) {
          c.*m = parse_enum<T>(key, value);
        } else if constexpr (std::is_same_v<T, double>) {
          c.*m = parse_double(key, value);
        } else {
          c.*m = parse_integer<T>(key, value);
        }
      },
      f->member);
}

void apply_setting(TrainConfig& c, const std::string& kv) {
  auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set expects key=value, got '" + kv + "'");
  set_value(c, kv.substr(0, eq), kv.substr(eq + 1));
}

std::vector<CurriculumStage> parse_curriculum(const std::string& text) {
  std::vector<CurriculumStage> out;
  if (text.empty()) return out;
  const std::string bad = "expects stages NAME:EPISODES separated by commas (NAME idle, random or rule), got '";
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const size_t colon = item.find(':');
    if (colon == std::string::npos) throw ConfigError("config key 'blue_curriculum' " + bad + text + "'");
    CurriculumStage st;
    st.blue = item.substr(0, colon);
    if (st.blue != "idle" && st.blue != "random" && st.blue != "rule")
      throw ConfigError("config key 'blue_curriculum': stage '" + item + "': " + bad + text + "'");
    try {
      size_t used = 0;
      st.episodes = std::stoi(item.substr(colon + 1), &used);
      if (used != item.size() - colon - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw ConfigError("config key 'blue_curriculum': stage '" + item + "': episodes must be an integer");
    }
    if (st.episodes < 1) throw ConfigError("config key 'blue_curriculum': stage '" + item + "': episodes must be >= 1");
    out.push_back(st);
    at = comma + 1;
  }
  return out;
}

const std::string& curriculum_blue(const std::vector<CurriculumStage>& stages, const std::string& final_blue,
                                   int episode) {
  int end = 0;
  for (const CurriculumStage& st : stages) {
    end += st.episodes;
    if (episode < end) return st.blue;
  }
  return final_blue;
}

void validate_config(const TrainConfig& c) {
  parse_curriculum(c.blue_curriculum);
  require(c.blue_curriculum.empty() || c.blue == "idle" || c.blue == "random" || c.blue == "rule",
          "blue_curriculum", "needs a scripted blue (idle, random or rule) after its stages, not '" + c.blue + "'");
  require(!c.blue.empty(), "blue", "must name a policy (idle, random, rule, maddpg, self) or a checkpoint");
  require(c.self_play_every >= 1, "self_play_every", "must be >= 1");
  require(c.self_play_pool >= 1 && c.self_play_pool <= 1000, "self_play_pool", "must be in 1..1000");
  require(c.episodes >= 1, "episodes", "must be >= 1");
  require(c.max_steps >= 1, "max_steps", "must be >= 1");
  require(c.envs >= 1 && c.envs <= 256, "envs", "must be in 1..256");
  require(c.threads >= 1 && c.threads <= 64, "threads", "must be in 1..64");
  require(c.hidden >= 1 && c.hidden <= 4096, "hidden", "must be in 1..4096");
  require(c.actor_lr > 0, "actor_lr", "must be > 0");
  require(c.critic_lr > 0, "critic_lr", "must be > 0");
  require(c.gamma > 0 && c.gamma <= 1, "gamma", "must be in (0, 1]");
  require(c.tau > 0 && c.tau <= 1, "tau", "must be in (0, 1]");
  require(c.grad_clip >= 0, "grad_clip", "must be >= 0 (0 disables clipping)");
  require(c.logit_reg >= 0, "logit_reg", "must be >= 0");
  require(c.gumbel_temperature > 0, "gumbel_temperature", "must be > 0");
  require(c.buffer_size == 0 || c.buffer_size >= 16, "buffer_size", "must be 0 (sized for the scenario) or >= 16");
  require(c.batch_size >= 1 && (c.buffer_size == 0 || c.batch_size <= c.buffer_size), "batch_size",
          "must be in 1..buffer_size");
  require(c.per_alpha >= 0, "per_alpha", "must be >= 0");
  require(c.per_beta0 >= 0 && c.per_beta0 <= 1, "per_beta0", "must be in [0, 1]");
  require(c.per_eps > 0, "per_eps", "must be > 0");
  require(c.nstep >= 1 && c.nstep <= 64, "nstep", "must be in 1..64");
  require(c.warmup_steps >= 0, "warmup_steps", "must be >= 0");
  require(c.train_every >= 1, "train_every", "must be >= 1");
  require(c.updates_per_round >= 1, "updates_per_round", "must be >= 1");
  require(c.explore_noise >= 0, "explore_noise", "must be >= 0");
  require(c.explore_noise_final >= 0, "explore_noise_final", "must be >= 0");
  require(c.explore_random >= 0 && c.explore_random <= 1, "explore_random", "must be in [0, 1]");
  require(c.explore_discrete >= 0 && c.explore_discrete <= 1, "explore_discrete", "must be in [0, 1]");
  require(c.critic_warmup_updates >= 0, "critic_warmup_updates", "must be >= 0");
  require(c.bc_reg_lr >= 0, "bc_reg_lr", "must be >= 0");
  require(c.bc_reg_steps >= 1 && c.bc_reg_steps <= 64, "bc_reg_steps", "must be in 1..64");
  require(c.sil_share >= 0 && c.sil_share <= 1, "sil_share", "must be in [0, 1]");
  require(c.sil_share == 0 || c.bc_reg_lr > 0, "sil_share", "needs bc_reg_lr > 0 (self-imitation is part of the BC term)");
  require(c.sil_capacity >= 1, "sil_capacity", "must be >= 1");
  require(!c.bc_source.empty(), "bc_source", "must be rule or a checkpoint path");
  require(c.bc_episodes >= 0, "bc_episodes", "must be >= 0");
  require(c.bc_epochs >= 0, "bc_epochs", "must be >= 0");
  require(c.bc_batch >= 1, "bc_batch", "must be >= 1");
  require(c.bc_lr > 0, "bc_lr", "must be > 0");
  require(c.bc_min_success >= 0 && c.bc_min_success <= 1, "bc_min_success", "must be in [0, 1]");
  require(c.bc_max_steps >= 0, "bc_max_steps", "must be >= 0");
  require(c.bc_dagger_iters >= 0 && c.bc_dagger_iters <= 100, "bc_dagger_iters", "must be in [0, 100]");
  require(c.bc_checkpoint == 0 || c.bc_checkpoint == 1, "bc_checkpoint", "must be 0 or 1");
  require(c.bc_dagger_episodes >= 0, "bc_dagger_episodes", "must be >= 0");
  require(c.bc_dagger_expert_share >= 0 && c.bc_dagger_expert_share <= 1, "bc_dagger_expert_share",
          "must be in [0, 1]");
  require(c.critic_opponent_obs == 0 || c.critic_opponent_obs == 1, "critic_opponent_obs", "must be 0 or 1");
  require(c.residual_logit > 0 && c.residual_logit <= 20, "residual_logit", "must be in (0, 20]");
  if (c.residual != Residual::None) {
    // The expert is the starting point: cloning it (or a BC term toward it) is
    // moot, and a blue side flying red's actors would need its own expert.
    require(c.bc_episodes == 0, "residual", "flies the expert from the start: set bc_episodes=0");
    require(c.bc_reg_lr == 0, "residual", "has no BC term: set bc_reg_lr=0");
    require(c.blue != "self", "residual", "cannot fly blue = self (blue would need an expert of its own)");
  }
  require(c.entity_width >= 1 && c.entity_width <= 1024, "entity_width", "must be in [1, 1024]");
  require(c.update_agents >= 0, "update_agents", "must be >= 0 (0 = every agent)");
  require(c.max_memory_gb >= 0, "max_memory_gb", "must be >= 0 (0 = 80 % of the available memory)");
  if (c.arch == Architecture::Entity) {
    // Shared per-type tensors are stepped by the MADDPG update and the warm-start
    // clone only; the per-unit imitation terms and experts during RL would move one
    // unit's copy away from its type's.
    require(c.bc_reg_lr == 0, "arch", "entity networks have no BC term: set bc_reg_lr=0");
    require(c.sil_share == 0, "arch", "entity networks have no self-imitation: set sil_share=0");
    require(c.residual == Residual::None, "arch", "entity networks have no residual actors: set residual=none");
    require(c.critic_opponent_obs == 0, "arch", "entity critics do not read the opponents' block: set critic_opponent_obs=0");
    require(c.blue != "self", "arch", "entity networks cannot fly blue = self");
  }
  require(c.checkpoint_every >= 1, "checkpoint_every", "must be >= 1");
  require(c.keep_checkpoints >= 1, "keep_checkpoints", "must be >= 1");
  require(c.checkpoint_buffer_max_mb >= 0, "checkpoint_buffer_max_mb", "must be >= 0");
}

std::string config_to_json(const TrainConfig& c) {
  nlohmann::ordered_json j;
  j["format"] = "skyisle.train_config";
  j["version"] = 1;
  for (const auto& f : fields())
    std::visit(
        [&](auto m) {
          using T = std::remove_reference_t<decltype(c.*m)>;
          if constexpr (is_config_enum<T>)
            j[f.key] = enum_name(c.*m);
          else
            j[f.key] = c.*m;
        },
        f.member);
  return j.dump(2) + "\n";
}

TrainConfig config_from_json(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw ConfigError(source + ": expected a JSON object");
  TrainConfig c;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    if (key == "format" || key == "version") continue;
    const Field* f = find_field(key);
    if (!f) throw ConfigError(source + ": " + unknown_key_message(key));
    const auto& v = it.value();
    std::visit(
        [&](auto m) {
          using T = std::remove_reference_t<decltype(c.*m)>;
          if constexpr (std::is_same_v<T, std::string>) {
            if (!v.is_string()) throw ConfigError(source + ": " + key + ": expected a string");
            c.*m = v.get<std::string>();
          } else if constexpr (is_config_enum<T>) {
            if (!v.is_string()) throw ConfigError(source + ": " + key + ": expected one of " + enum_choices<T>());
            try {
              c.*m = parse_enum<T>(key, v.get<std::string>());
            } catch (const ConfigError& e) {
              throw ConfigError(source + ": " + e.what());
            }
          } else if constexpr (std::is_same_v<T, double>) {
            if (!v.is_number()) throw ConfigError(source + ": " + key + ": expected a number");
            c.*m = v.get<double>();
          } else {
            if (!v.is_number_integer())
              throw ConfigError(source + ": " + key + ": expected an integer");
            if constexpr (std::is_same_v<T, uint64_t>) {
              if (v.is_number_unsigned()) {
                c.*m = v.get<uint64_t>();
              } else {
                auto s = v.get<int64_t>();
                if (s < 0) throw ConfigError(source + ": " + key + ": must be >= 0");
                c.*m = uint64_t(s);
              }
            } else {
              auto s = v.get<int64_t>();
              if constexpr (std::is_same_v<T, int>) {
                if (s < INT32_MIN || s > INT32_MAX)
                  throw ConfigError(source + ": " + key + ": out of range");
              }
              c.*m = T(s);
            }
          }
        },
        f->member);
  }
  try {
    validate_config(c);
  } catch (const ConfigError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return c;
}

TrainConfig load_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return config_from_json(ss.str(), path);
}

}  // namespace skyisle::rl
