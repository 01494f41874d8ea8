// rl/maddpg_learner.cpp — see maddpg_learner.h.
#include "rl/maddpg_learner.h"

#include <cstdio>

#include "rl/checkpoint.h"
#include "rl/network_config.h"
#include "rl/replay_state_io.h"
#include "rl/run_state.h"
#include "rl/warm_start.h"
#include "sim/world/types.h"

namespace skyisle::rl {

MaddpgLearner::MaddpgLearner(const TrainConfig& cfg, int team, Variant variant, uint64_t salt,
                             const sim::Arena& arena, WorkerPool* pool, const std::string& expert)
    : cfg_(cfg) {
  cfg_.variant = variant;
  TeamSpec spec = make_team_spec(arena, team, expert);
  const int opponent_obs = cfg.critic_opponent_obs ? team_obs_size(arena, 1 - team) : 0;
  MaddpgConfig mc = maddpg_config(cfg, std::max(cfg.batch_size, cfg.envs), opponent_obs, !spec.expert.empty());
  mc.seed = sim::mix_seed(cfg.seed, salt);
  maddpg_ = std::make_unique<Maddpg>(spec.agents, mc, pool,
                                cfg.arch == Architecture::Entity ? make_entity_team(spec) : EntityTeam{});
  ReplayConfig rc;
  rc.capacity = size_t(cfg.buffer_size);
  rc.agents = spec.agents;
  rc.critic_obs = opponent_obs;
  rc.num_streams = cfg.envs;
  rc.n_step = cfg_.effective_nstep();
  rc.gamma = float(cfg.gamma);
  rc.prioritized = cfg_.uses_per();
  rc.alpha = cfg.per_alpha;
  rc.priority_eps = cfg.per_eps;
  per_ = cfg_.uses_per();
  replay_ = std::make_unique<PrioritizedReplay>(rc);
  batch_ = ReplayBatchStorage(cfg.batch_size, replay_->total_obs(), replay_->total_act(), int(spec.agents.size()));
  prio_.assign(size_t(cfg.batch_size), 0.0f);
  for (size_t i = 0; i < spec.agents.size(); ++i) explore_rng_.emplace_back(sim::mix_seed(cfg.seed, salt * 1000 + i));
  sample_rng_ = sim::Rng(sim::mix_seed(cfg.seed, salt + 7));
  rew_.assign(size_t(cfg.envs) * spec.agents.size(), 0.0f);
  frozen_actor_updates_ = team == 0 ? cfg.critic_warmup_updates : 0;
  side_.init(team, std::move(spec), maddpg_.get(), opponent_obs, cfg.envs, arena);
}

MaddpgLearner::~MaddpgLearner() = default;

// ---------- rollouts ----------

void MaddpgLearner::begin_round(double progress) {
  progress_ = progress;
  beta_ = cfg_.per_beta0 + (1.0 - cfg_.per_beta0) * progress;
  aloss_ = closs_ = q_ = 0;
  round_updates_ = 0;
}

void MaddpgLearner::begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed) {
  side_.begin_episode(env, arena, episode_seed);
  if (sil_) sil_->begin_episode(env);
}

void MaddpgLearner::observe(int env, const sim::Arena& arena, bool final) { side_.observe(env, arena, final); }

void MaddpgLearner::act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) {
  Exploration x;
  x.sigma = float(cfg_.explore_noise + (cfg_.explore_noise_final - cfg_.explore_noise) * progress_);
  x.temperature = float(cfg_.gumbel_temperature);
  x.random_share = float(cfg_.explore_random);
  x.discrete_share = cfg_.explore_discrete;
  x.rngs = &explore_rng_;
  side_.act(active, tasks, &x, actions);
}

void MaddpgLearner::before_step(int env, const sim::Arena& arena) {
  if (sil_) sil_->record_step(env, side_, arena);
}

void MaddpgLearner::add_transition(int env, const sim::Arena& arena) {
  const sim::WorldState& ws = arena.state();
  const bool term = ws.terminated, trunc = ws.truncated && !ws.terminated;
  const size_t N = side_.spec().agents.size();
  float* rw = rew_.data() + size_t(env) * N;
  for (size_t u = 0; u < N; ++u) rw[u] = ws.reward[size_t(ws.slot(side_.team(), int(u)))];
  replay_->add(env, side_.obs_row(env), side_.act_row(env), rw, term, trunc,
               ws.done() ? side_.final_obs_row(env) : nullptr);
}

void MaddpgLearner::end_episode(int env, const sim::Arena& arena) {
  if (sil_) sil_->keep_episode(env, side_, arena.metrics(side_.team()));
}

// ---------- updates ----------

// Critic-only updates: the actors' learning rate at 0 while they last; the
// actors then start learning at actor_lr with fresh Adam moments.
void MaddpgLearner::set_actor_lr(float lr) {
  for (int i = 0; i < maddpg_->num_agents(); ++i) maddpg_->nets(i).actor_opt.config().lr = lr;
}
void MaddpgLearner::thaw_actors() {
  set_actor_lr(float(cfg_.actor_lr));
  for (int i = 0; i < maddpg_->num_agents(); ++i) maddpg_->nets(i).actor_opt.reset();
}

void MaddpgLearner::update() {
  PrioritizedReplay& r = *replay_;
  if (r.sampleable() < size_t(cfg_.batch_size) || r.steps_added() < uint64_t(cfg_.warmup_steps)) return;
  ReplayBatch view = batch_.view();
  for (int u = 0; u < cfg_.updates_per_round; ++u) {
    const bool frozen = maddpg_->updates() < frozen_actor_updates_;
    if (frozen) set_actor_lr(0.0f);
    r.sample(cfg_.batch_size, beta_, sample_rng_, view);
    MaddpgBatch mb{cfg_.batch_size, view.obs, view.actions, view.returns, view.next_obs, view.discount,
                   per_ ? view.weights : nullptr};
    UpdateStats st = maddpg_->update(mb, prio_.data());
    if (frozen) {
      if (maddpg_->updates() == frozen_actor_updates_)
        thaw_actors();
      else
        set_actor_lr(float(cfg_.actor_lr));
    }
    if (per_) r.update_priorities(view.indices, prio_.data(), cfg_.batch_size);
    if (bc_term_)
      for (int b = 0; b < cfg_.bc_reg_steps; ++b) bc_term_->step(*maddpg_);
    aloss_ += st.actor_loss;
    closs_ += st.critic_loss;
    q_ += st.mean_q;
    round_updates_++;
  }
}

LearnerLosses MaddpgLearner::round_losses() const {
  LearnerLosses l;
  const double nu = double(std::max<int64_t>(1, round_updates_));
  l.actor_loss = aloss_ / nu;
  l.critic_loss = closs_ / nu;
  l.mean_q = q_ / nu;
  l.updates = round_updates_;
  l.beta = per_ ? beta_ : 1.0;
  return l;
}

// critic_warmup_updates MADDPG updates with the actors' learning rate at 0 (their
// parameters and targets stay the clone's), on the replay, which holds the
// demonstrations' transitions; the actors' Adam state is then cleared.
void MaddpgLearner::critic_warmup(const MessageCallback& msg) {
  if (cfg_.critic_warmup_updates <= 0) return;
  PrioritizedReplay& r = *replay_;
  if (r.sampleable() < size_t(cfg_.batch_size)) {
    if (msg) msg("critic warm-up skipped: the replay holds fewer than batch_size transitions");
    return;
  }
  set_actor_lr(0.0f);
  ReplayBatch view = batch_.view();
  double closs = 0, q = 0;
  for (int u = 0; u < cfg_.critic_warmup_updates; ++u) {
    r.sample(cfg_.batch_size, cfg_.per_beta0, sample_rng_, view);
    MaddpgBatch mb{cfg_.batch_size, view.obs, view.actions, view.returns, view.next_obs, view.discount,
                   per_ ? view.weights : nullptr};
    UpdateStats st = maddpg_->update(mb, prio_.data());
    if (per_) r.update_priorities(view.indices, prio_.data(), cfg_.batch_size);
    closs = st.critic_loss;
    q = st.mean_q;
  }
  thaw_actors();
  if (msg) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "critic warm-up: %d updates on %zu transitions, last critic loss %.4g, mean Q %.4g",
                  cfg_.critic_warmup_updates, r.sampleable(), closs, q);
    msg(buf);
  }
}

// ---------- warm start ----------

void MaddpgLearner::warm_start(const WarmStartSetup& setup, const MessageCallback& msg) {
  if (!cfg_.uses_bc() || cfg_.bc_episodes <= 0) return;
  Demonstrations d = clone_teacher(cfg_, *setup.scenario, setup.demo_blue, side_, *maddpg_, replay_.get(), msg);
  critic_warmup(msg);
  bc_term_ = make_bc_term(cfg_, std::move(d), *maddpg_);
  if (bc_term_ && cfg_.sil_share > 0) sil_ = std::make_unique<SelfImitation>(cfg_, side_, *bc_term_);
}

std::vector<std::string> MaddpgLearner::end_of_run_notes() const {
  if (!bc_term_ || !sil_) return {};
  return {"self-imitation: " + std::to_string(sil_->episodes_kept()) + " won episodes kept, " +
          std::to_string(bc_term_->own_added()) + " unit-steps added (" + std::to_string(bc_term_->own_samples(0)) +
          " held for agent 0)"};
}

// ---------- checkpoint ----------

void MaddpgLearner::save_spec(SafetensorsWriter& w) const {
  w.set_metadata(std::string(sim::team_name(team())) + ".spec",
                 team_spec_to_json(spec(), cfg_.arch == Architecture::Entity));
}

void MaddpgLearner::check_spec(const SafetensorsFile& f, const std::string& path) const {
  const std::string side = sim::team_name(team());
  check_team_compatible(team_spec_from_json(f.metadata_value(side + ".spec"), path), spec(), path,
                        "this scenario (" + side + ")");
}

size_t MaddpgLearner::buffer_bytes() const { return ReplayStateIO::state_bytes(*replay_); }
size_t MaddpgLearner::full_buffer_bytes() const { return ReplayStateIO::full_state_bytes(*replay_); }

void MaddpgLearner::save(SafetensorsWriter& w, bool with_buffer) const {
  const std::string side = sim::team_name(team());
  add_team_tensors(w, side, *maddpg_, true);
  std::vector<const sim::Rng*> rngs;
  for (const auto& r : explore_rng_) rngs.push_back(&r);
  rngs.push_back(&sample_rng_);
  save_rngs(w, side + ".rollout_rng", rngs);
  if (with_buffer) ReplayStateIO::save(*replay_, side + ".replay", w);
}

void MaddpgLearner::load(const SafetensorsFile& f, bool with_buffer) {
  const std::string side = sim::team_name(team());
  read_team_tensors(f, side, *maddpg_, true);
  std::vector<sim::Rng*> rngs;
  for (auto& r : explore_rng_) rngs.push_back(&r);
  rngs.push_back(&sample_rng_);
  load_rngs(f, side + ".rollout_rng", rngs);
  if (with_buffer) ReplayStateIO::load(*replay_, side + ".replay", f);
}

}  // namespace skyisle::rl
