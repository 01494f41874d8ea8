// rl/opponents.cpp — see opponents.h.
#include "rl/opponents.h"

#include <filesystem>

#include "rl/actor_policy.h"
#include "rl/league_opponent.h"
#include "rl/network_config.h"

namespace skyisle::rl {
namespace fs = std::filesystem;

// ---------- one side's policy from one argument ----------

SidePolicy scripted_side_policy(const std::string& name) {
  SidePolicy sp;
  sp.policy = sim::make_policy(name);
  if (sp.policy) sp.label = name;
  return sp;
}

std::unique_ptr<LoadedPolicy> load_side_networks(const std::string& path, const std::string& stored_side, int team,
                                                 const sim::Arena& arena, const std::string& what, int max_batch,
                                                 TeamSpec* fitted_spec) {
  auto lp = std::make_unique<LoadedPolicy>(load_policy(path, stored_side, max_batch));
  TeamSpec env = make_team_spec(arena, team, lp->spec.expert);
  fit_policy_to(*lp, env, what);
  if (fitted_spec) *fitted_spec = std::move(env);
  return lp;
}

std::string checkpoint_label(const LoadedPolicy& lp, const std::string& stored_side) {
  return std::string(variant_name(lp.config.variant)) + (stored_side == "blue" ? "(blue):" : ":") + lp.path;
}

SidePolicy checkpoint_side_policy(const std::string& path, const std::string& stored_side, int team,
                                  const sim::Arena& arena, const std::string& what, std::string label) {
  SidePolicy sp;
  sp.nets = load_side_networks(path, stored_side, team, arena, what, 1);
  sp.checkpoint = sp.nets->path;
  sp.label = label.empty() ? checkpoint_label(*sp.nets, stored_side) : std::move(label);
  sp.policy = std::make_unique<ActorPolicy>(*sp.nets->nets, sp.nets->spec, sp.label);
  return sp;
}

// ---------- scripted ----------

ScriptedOpponent::ScriptedOpponent(const std::string& name, const std::string& curriculum, int envs)
    : name_(name), curriculum_(parse_curriculum(curriculum)) {
  for (int k = 0; k < envs; ++k) per_env_.push_back(sim::make_policy(name));
}

void ScriptedOpponent::begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed, int episode) {
  std::unique_ptr<sim::Policy>& p = per_env_[size_t(env)];
  if (!curriculum_.empty()) {
    // Opponent curriculum: a new scripted blue when this episode's stage changes it.
    const std::string& b = curriculum_blue(curriculum_, name_, episode);
    if (b != p->name()) p = sim::make_policy(b);
  }
  p->reset(arena, 1, sim::mix_seed(episode_seed, 7));
}

void ScriptedOpponent::act_env(int env, const sim::Arena& arena, std::span<sim::UavAction> blue) {
  per_env_[size_t(env)]->act(arena, 1, blue);
}

// ---------- snapshots of red's actors ----------

std::vector<float> actor_snapshot(const Maddpg& nets) {
  std::vector<float> p;
  for (int i = 0; i < nets.num_agents(); ++i) {
    const Network& a = *nets.nets(i).actor;
    p.insert(p.end(), a.params(), a.params() + a.num_params());
  }
  return p;
}

void load_actor_snapshot(std::span<const float> params, Maddpg& nets) {
  size_t need = 0;
  for (int i = 0; i < nets.num_agents(); ++i) need += nets.nets(i).actor->num_params();
  if (need != params.size())
    throw std::invalid_argument("actor snapshot of " + std::to_string(params.size()) + " parameters, the networks hold " +
                                std::to_string(need));
  size_t at = 0;
  for (int i = 0; i < nets.num_agents(); ++i) {
    Network& a = *nets.nets(i).actor;
    std::copy_n(params.data() + at, a.num_params(), a.params());
    at += a.num_params();
  }
}

std::unique_ptr<Maddpg> snapshot_networks(const TrainConfig& cfg, const TeamSpec& spec, int max_batch, uint64_t seed,
                                          WorkerPool* pool) {
  MaddpgConfig mc = maddpg_config(cfg, max_batch, 0, !spec.expert.empty());
  mc.seed = seed;
  mc.actors_only = true;  // they only act: one per env must not cost a learner's memory
  return std::make_unique<Maddpg>(spec.agents, mc, pool,
                                  cfg.arch == Architecture::Entity ? make_entity_team(spec) : EntityTeam{});
}

// ---------- self-play ----------

void SnapshotPool::add(std::vector<float> params) {
  pool_.push_back(std::move(params));
  if (int(pool_.size()) > capacity_) pool_.pop_front();
}

const std::vector<float>& SnapshotPool::pick(sim::Rng& rng) const { return pool_[rng.below(uint32_t(pool_.size()))]; }

namespace {
const Maddpg& snapshot_source(const Learner& red) {
  if (!red.actor_networks()) throw ConfigError("config key 'blue': self-play needs a learner with MADDPG actors");
  return *red.actor_networks();
}
}  // namespace

SelfPlayOpponent::SelfPlayOpponent(const TrainConfig& cfg, const Learner& red, const sim::Arena& arena,
                                   WorkerPool* pool)
    : red_(snapshot_source(red)), every_(cfg.self_play_every), pool_(cfg.self_play_pool), rng_(sim::mix_seed(cfg.seed, 0x5e1f)) {
  // Red's own actors fly blue through the side-symmetric frame: the teams must match.
  TeamSpec spec = make_team_spec(arena, 1);
  check_team_compatible(red.spec(), spec, "blue = self", "the blue side of this scenario");
  nets_ = snapshot_networks(cfg, spec, std::max(cfg.batch_size, cfg.envs), sim::mix_seed(cfg.seed, 303), pool);
  side_.init(1, std::move(spec), nets_.get(), 0, cfg.envs, arena);
}

void SelfPlayOpponent::begin_round(int episodes_done) {
  if (pool_.empty() || episodes_done >= next_snapshot_) {
    pool_.add(actor_snapshot(red_));
    next_snapshot_ = episodes_done + every_;
  }
  load_actor_snapshot(pool_.pick(rng_), *nets_);
}

void SelfPlayOpponent::begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed, int) {
  side_.begin_episode(env, arena, episode_seed);
}
void SelfPlayOpponent::observe(int env, const sim::Arena& arena, bool final) { side_.observe(env, arena, final); }
void SelfPlayOpponent::act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) {
  side_.act(active, tasks, nullptr, actions);
}

// ---------- a frozen checkpoint ----------

FrozenOpponent::FrozenOpponent(const std::string& path, const sim::Arena& arena, int envs) {
  TeamSpec spec;
  policy_ = load_side_networks(path, "red", 1, arena, "the blue side of this scenario", std::max(envs, 1), &spec);
  side_.init(1, std::move(spec), policy_->nets.get(), 0, envs, arena);
}

void FrozenOpponent::begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed, int) {
  side_.begin_episode(env, arena, episode_seed);
}
void FrozenOpponent::observe(int env, const sim::Arena& arena, bool final) { side_.observe(env, arena, final); }
void FrozenOpponent::act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) {
  side_.act(active, tasks, nullptr, actions);
}

// ---------- the factory ----------

BlueSide make_blue_side(const TrainConfig& cfg, const Learner& red, const sim::Arena& arena, WorkerPool* pool) {
  BlueSide side;
  const std::string& b = cfg.blue;
  if (cfg.league == 1) {
    auto league = std::make_unique<LeagueOpponent>(cfg, red, arena, pool);
    side.league = league.get();
    side.opponent = std::move(league);
  } else if (b == "maddpg") {
    // The paper's opponent: standard MADDPG, learning at the same time.
    side.learner = std::make_unique<MaddpgLearner>(cfg, 1, Variant::Maddpg, 202, arena, pool, "");
  } else if (b == "self") {
    side.opponent = std::make_unique<SelfPlayOpponent>(cfg, red, arena, pool);
  } else if (sim::make_policy(b)) {
    side.opponent = std::make_unique<ScriptedOpponent>(b, cfg.blue_curriculum, cfg.envs);
  } else if (fs::exists(b) || b.find(".safetensors") != std::string::npos) {
    side.opponent = std::make_unique<FrozenOpponent>(b, arena, cfg.envs);
  } else {
    throw ConfigError("config key 'blue': '" + b + "' is neither a policy (" +
                      std::string(sim::scripted_policy_names()) + ", maddpg, self) nor a checkpoint file");
  }
  return side;
}

}  // namespace skyisle::rl
