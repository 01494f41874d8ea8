// rl/mappo_learner.cpp — see mappo_learner.h.
#include "rl/mappo_learner.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "rl/checkpoint.h"
#include "rl/network_config.h"
#include "rl/run_state.h"
#include "sim/world/side_frame.h"
#include "sim/world/types.h"

namespace skyisle::rl {

double mappo_storage_bytes(const TeamSpec& spec, const TrainConfig& cfg) {
  double obs = 0, per_agent = 0;
  for (const AgentSpec& a : spec.agents) {
    obs += a.obs_dim;
    // u [K], choice [3], and logp, vpred, reward, vden, adv, ret, target, scratch.
    per_agent += 4.0 * (a.continuous + kPpoDiscreteSlots + 8);
  }
  const double steps = double(cfg.max_steps) * double(cfg.envs);
  return steps * (4.0 * obs + per_agent + 4.0);
}

MappoLearner::MappoLearner(const TrainConfig& cfg, int team, uint64_t salt, const sim::Arena& arena,
                           WorkerPool* pool)
    : cfg_(cfg), pool_(pool) {
  if (cfg.arch != Architecture::Entity)
    throw ConfigError("config key 'algo': mappo needs entity networks: set arch=entity");
  TeamSpec spec = make_team_spec(arena, team, "");
  max_b_ = std::max(cfg.batch_size, cfg.envs);
  MaddpgConfig mc = maddpg_config(cfg, max_b_, 0, false);
  mc.seed = sim::mix_seed(cfg.seed, salt);
  nets_ = std::make_unique<Maddpg>(spec.agents, mc, pool, make_entity_team(spec));
  N_ = nets_->num_agents();
  E_ = cfg.envs;
  T_ = cfg.max_steps;
  RO_ = nets_->total_obs();
  D_ = nets_->critic_input();
  uavs_ = arena.num_uavs();
  team_base_ = team == 0 ? 0 : arena.team_size(0);
  AdamConfig ac;
  ac.lr = float(cfg.ppo_lr);
  ac.clip = cfg.ppo_grad_clip > 0 ? ClipMode::GlobalNorm : ClipMode::None;
  ac.clip_norm = float(cfg.ppo_grad_clip);
  for (int i = 0; i < N_; ++i) {
    nets_->nets(i).actor_opt.config() = ac;
    nets_->nets(i).critic_opt.config() = ac;
  }
  loss_.clip = float(cfg.ppo_clip);
  loss_.value_clip = float(cfg.ppo_value_clip);
  loss_.value_coef = float(cfg.ppo_value_coef);
  loss_.entropy_coef = float(cfg.ppo_entropy_coef);
  K_ = spec.heads.front().continuous;
  if (K_ > 8) throw ConfigError("config key 'algo': mappo supports at most 8 continuous heads");

  const auto& groups = nets_->network_groups();
  group_of_.assign(size_t(N_), 0);
  types_.resize(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    for (int i : groups[g]) group_of_[size_t(i)] = int(g);
    const AgentSpec& a = spec.agents[size_t(groups[g].front())];
    TypeState& ts = types_[g];
    ts.log_std.assign(size_t(K_), float(cfg.ppo_log_std_init));
    ts.d_log_std.assign(size_t(K_), 0.0f);
    AdamConfig lc = ac;
    lc.clip = ClipMode::None;  // two floats: the networks' clip does not concern them
    ts.opt = Adam(size_t(K_), lc);
    const size_t B = size_t(max_b_);
    ts.obs.assign(B * size_t(a.obs_dim), 0.0f);
    ts.d_raw.assign(B * size_t(a.action_dim()), 0.0f);
    ts.u.assign(B * size_t(K_), 0.0f);
    ts.choice.assign(B * kPpoDiscreteSlots, 0);
    ts.logp.assign(B, 0.0f);
    ts.adv.assign(B, 0.0f);
  }
  // The update's tasks, costliest first (see end_round): each type's policy part
  // (one actor, every unit of the type), largest type first, then one value
  // part per agent.
  for (size_t g = 0; g < groups.size(); ++g) update_tasks_.push_back(-1 - int(g));
  std::stable_sort(update_tasks_.begin(), update_tasks_.end(),
                   [&](int a, int b) { return groups[size_t(-1 - a)].size() > groups[size_t(-1 - b)].size(); });
  for (int i = 0; i < N_; ++i) update_tasks_.push_back(i);
  value_scratch_.resize(size_t(pool ? pool->size() : 1));
  for (ValueScratch& vs : value_scratch_) {
    const size_t B = size_t(max_b_);
    vs.rows.assign(B * size_t(D_), 0.0f);  // the action columns stay 0: V(s) reads no action
    vs.d_value.assign(B, 0.0f);
    vs.vold.assign(B, 0.0f);
    vs.target.assign(B, 0.0f);
  }
  value_stats_.assign(size_t(N_), PpoLossStats{});
  live_rows_.assign(groups.size(), 0);
  const size_t S = size_t(T_) * size_t(E_), SN = S * size_t(N_);
  rows_.assign(S * size_t(RO_), 0.0f);
  u_.assign(SN * size_t(K_), 0.0f);
  choice_.assign(SN * kPpoDiscreteSlots, 0);
  for (auto* v : {&logp_, &vpred_, &reward_, &vden_, &adv_, &ret_, &target_, &scratch_}) v->assign(SN, 0.0f);
  last_value_.assign(size_t(E_) * size_t(N_), 0.0f);
  len_.assign(size_t(E_) * size_t(N_), 0);
  end_.assign(size_t(E_) * size_t(N_), SegmentEnd::Terminated);
  steps_.assign(size_t(E_), 0);
  final_row_.assign(size_t(D_), 0.0f);
  order_.assign(S, 0);
  for (int i = 0; i < N_; ++i) act_rng_.emplace_back(sim::mix_seed(cfg.seed, salt * 1000 + uint64_t(i)));
  sample_rng_ = sim::Rng(sim::mix_seed(cfg.seed, salt + 7));
  side_.init(team, std::move(spec), nets_.get(), 0, cfg.envs, arena);
}

MappoLearner::~MappoLearner() = default;

// ---------- rollouts ----------

void MappoLearner::begin_round(double) {
  std::fill(steps_.begin(), steps_.end(), 0);
  std::fill(len_.begin(), len_.end(), 0);
  ploss_ = vloss_ = ent_ = mean_v_ = 0;
  round_updates_ = 0;
}

void MappoLearner::begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed) {
  side_.begin_episode(env, arena, episode_seed);
  steps_[size_t(env)] = 0;
}

void MappoLearner::observe(int env, const sim::Arena& arena, bool final) { side_.observe(env, arena, final); }

const float* MappoLearner::values(int i, const float* rows, int B) {
  return nets_->nets(i).critic->forward(rows, B);
}

void MappoLearner::act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) {
  const int n = int(active.size());
  // This step's observations into the storage (the critic rows of the value pass).
  for (int k : active) {
    if (steps_[size_t(k)] >= T_) throw std::logic_error("MappoLearner: an episode ran past max_steps");
    std::copy_n(side_.obs_row(k), RO_, rows_.data() + idx(steps_[size_t(k)], k) * size_t(RO_));
  }
  const auto& groups = nets_->network_groups();
  const TeamSpec& spec = side_.spec();
  tasks.run(int(groups.size()), [&](int g) {
    const std::vector<int>& grp = groups[size_t(g)];
    TypeState& ts = types_[size_t(g)];
    const int rep = grp.front();
    const int O = spec.agents[size_t(rep)].obs_dim, A = spec.agents[size_t(rep)].action_dim();
    const int rows = int(grp.size()) * n;  // row r: agent grp[r / n] in active env r % n
    float* av = ts.d_raw.data();           // one action vector (d_raw is free while acting)
    for (int r0 = 0; r0 < rows; r0 += max_b_) {
      const int b = std::min(max_b_, rows - r0);
      for (int r = 0; r < b; ++r) {
        const int i = grp[size_t((r0 + r) / n)], k = active[size_t((r0 + r) % n)];
        std::copy_n(side_.obs_row(k) + side_.obs_offsets()[size_t(i)], O, ts.obs.data() + size_t(r) * O);
      }
      const float* raw = nets_->actor_forward(rep, ts.obs.data(), b);
      for (int r = 0; r < b; ++r) {
        const int i = grp[size_t((r0 + r) / n)], k = active[size_t((r0 + r) % n)];
        const size_t c = idx(steps_[size_t(k)], k) * size_t(N_) + size_t(i);
        const HeadLayout& h = spec.heads[size_t(i)];
        logp_[c] = float(sample_hybrid(h, raw + size_t(r) * A, ts.log_std.data(), act_rng_[size_t(i)],
                                       u_.data() + c * size_t(K_), choice_.data() + c * kPpoDiscreteSlots));
        hybrid_action_vector(h, u_.data() + c * size_t(K_), choice_.data() + c * kPpoDiscreteSlots, av);
        actions[size_t(k) * size_t(uavs_) + size_t(team_base_ + i)] =
            sim::to_world_action(to_uav_action(h, av), side_.team());
      }
    }
  });
}

void MappoLearner::add_transition(int env, const sim::Arena& arena) {
  const sim::WorldState& ws = arena.state();
  const int t = steps_[size_t(env)];
  const size_t base = idx(t, env) * size_t(N_);
  for (int i = 0; i < N_; ++i) reward_[base + size_t(i)] = ws.reward[size_t(ws.slot(side_.team(), i))];
  steps_[size_t(env)] = t + 1;
  stored_ += N_;
  if (!ws.done()) return;
  const bool term = ws.terminated;
  const size_t col = size_t(env) * size_t(N_);
  std::copy_n(side_.final_obs_row(env), RO_, final_row_.data());
  for (int i = 0; i < N_; ++i) {
    len_[col + size_t(i)] = t + 1;
    end_[col + size_t(i)] = term ? SegmentEnd::Terminated : SegmentEnd::Truncated;
    // Truncation: the final observation's value stands for the rest (rl/gae.h).
    last_value_[col + size_t(i)] = term ? 0.0f : float(vnorm_.denormalise(values(i, final_row_.data(), 1)[0]));
  }
}

// ---------- training ----------

// One minibatch's update is split into tasks that write memory of their own, so
// that the two cores share the work evenly (a type of five fighters beside one of
// two recons would otherwise leave a core idle) and the result is the same for
// any thread count and schedule: per type the policy part (its one actor and
// log-std, every unit of the type in order) and per agent the value part (its own
// value network object, whose gradient is summed into the type's afterwards, in
// agent order). Each network sees the same rows in the same order as one pass
// over the type would give it.
void MappoLearner::train_policy(int g, const int32_t* steps, int count) {
  const std::vector<int>& grp = nets_->network_groups()[size_t(g)];
  TypeState& ts = types_[size_t(g)];
  const int rep = grp.front();
  const TeamSpec& spec = side_.spec();
  const int O = spec.agents[size_t(rep)].obs_dim;
  AgentNets& rn = nets_->nets(rep);
  rn.actor->zero_grad();
  std::fill(ts.d_log_std.begin(), ts.d_log_std.end(), 0.0f);
  ts.stats = PpoLossStats{};
  if (live_rows_[size_t(g)] == 0) return;
  const float scale = 1.0f / float(live_rows_[size_t(g)]);
  for (int i : grp) {
    const HeadLayout& h = spec.heads[size_t(i)];
    const int off = side_.obs_offsets()[size_t(i)];
    for (int c0 = 0; c0 < count;) {
      int b = 0;  // the next max_batch live rows of agent i
      for (; c0 < count && b < max_b_; ++c0) {
        if (!live(steps[c0], i)) continue;
        const int r = b++;
        const size_t s = size_t(steps[c0]), c = s * size_t(N_) + size_t(i);
        std::copy_n(rows_.data() + s * size_t(RO_) + off, O, ts.obs.data() + size_t(r) * O);
        std::copy_n(u_.data() + c * size_t(K_), K_, ts.u.data() + size_t(r) * K_);
        std::copy_n(choice_.data() + c * kPpoDiscreteSlots, kPpoDiscreteSlots,
                    ts.choice.data() + size_t(r) * kPpoDiscreteSlots);
        ts.logp[size_t(r)] = logp_[c];
        ts.adv[size_t(r)] = adv_[c];
      }
      if (b == 0) break;
      const float* raw = nets_->actor_forward(rep, ts.obs.data(), b);
      PpoRows pr{b, raw, ts.log_std.data(), ts.u.data(), ts.choice.data(), ts.logp.data(), ts.adv.data(),
                 nullptr, nullptr, nullptr};
      ppo_loss(h, loss_, pr, adv_stats_, scale, ts.d_raw.data(), ts.d_log_std.data(), nullptr, &ts.stats);
      rn.actor->backward(ts.d_raw.data(), b, true, false);
    }
  }
}

void MappoLearner::train_value(int i, const int32_t* steps, int count, ValueScratch& vs) {
  Network& critic = *nets_->nets(i).critic;
  critic.zero_grad();
  value_stats_[size_t(i)] = PpoLossStats{};
  const int live_rows = live_rows_[size_t(group_of_[size_t(i)])];
  if (live_rows == 0) return;
  const float scale = 1.0f / float(live_rows);
  for (int c0 = 0; c0 < count;) {
    int b = 0;
    for (; c0 < count && b < max_b_; ++c0) {
      if (!live(steps[c0], i)) continue;
      const int r = b++;
      const size_t s = size_t(steps[c0]), c = s * size_t(N_) + size_t(i);
      std::copy_n(rows_.data() + s * size_t(RO_), RO_, vs.rows.data() + size_t(r) * D_);
      vs.vold[size_t(r)] = vpred_[c];
      vs.target[size_t(r)] = target_[c];
    }
    if (b == 0) break;
    const float* v = critic.forward(vs.rows.data(), b);
    ppo_value_loss(loss_, b, v, vs.vold.data(), vs.target.data(), scale, vs.d_value.data(),
                   &value_stats_[size_t(i)]);
    critic.backward(vs.d_value.data(), b, true, false);
  }
}

// The type's Adam steps on the mean gradient over its units' live rows.
void MappoLearner::step_type(int g) {
  const std::vector<int>& grp = nets_->network_groups()[size_t(g)];
  TypeState& ts = types_[size_t(g)];
  for (int i : grp) ts.stats.value += value_stats_[size_t(i)].value;
  if (live_rows_[size_t(g)] == 0) return;
  const int rep = grp.front();
  AgentNets& rn = nets_->nets(rep);
  // The type's value gradient: every agent's critic object holds its part.
  const size_t P = rn.critic->num_params();
  float* cg = rn.critic->grads();
  for (int i : grp)
    if (i != rep) {
      const float* o = nets_->nets(i).critic->grads();
      for (size_t p = 0; p < P; ++p) cg[p] += o[p];
    }
  rn.actor_opt.step(rn.actor->params(), rn.actor->grads());
  rn.critic_opt.step(rn.critic->params(), cg);
  ts.opt.step(ts.log_std.data(), ts.d_log_std.data());
  if (grp.size() > 1) nets_->share_from(rep);
}

void MappoLearner::end_round() {
  // GAE over the [T][E*N] storage with the values de-normalised.
  int S = 0;
  for (int k = 0; k < E_; ++k)
    for (int t = 0; t < steps_[size_t(k)]; ++t) order_[size_t(S++)] = int32_t(idx(t, k));
  if (S == 0) return;
  // Death masking (Yu et al. 2022, section 4): a unit's stream ends at the first
  // step it starts dead (own alive flag 0, sim/world/observation.cpp); its actions after
  // that change nothing, so those steps train neither its policy nor its value,
  // and its last live step is terminal for it.
  for (int k = 0; k < E_; ++k)
    for (int i = 0; i < N_; ++i) {
      const size_t col = size_t(k) * size_t(N_) + size_t(i);
      const size_t alive_at = size_t(side_.obs_offsets()[size_t(i)] + side_.spec().slots[size_t(i)].own);
      for (int t = 0; t < len_[col]; ++t)
        if (rows_[idx(t, k) * size_t(RO_) + alive_at] == 0.0f) {
          len_[col] = t;
          end_[col] = SegmentEnd::Terminated;
          break;
        }
    }
  // V_i(s_t) of every stored step, batched over the round (the value networks do
  // not change during a rollout, so this is the value act() would have seen).
  const int G = int(types_.size());
  run_tasks_on_workers(pool_, N_, [&](int i, int w) {
    ValueScratch& vs = value_scratch_[size_t(w)];
    for (int s0 = 0; s0 < S; s0 += max_b_) {
      const int b = std::min(max_b_, S - s0);
      for (int r = 0; r < b; ++r)
        std::copy_n(rows_.data() + size_t(order_[size_t(s0 + r)]) * size_t(RO_), RO_, vs.rows.data() + size_t(r) * D_);
      const float* v = values(i, vs.rows.data(), b);
      for (int r = 0; r < b; ++r) {
        const size_t c = size_t(order_[size_t(s0 + r)]) * size_t(N_) + size_t(i);
        vpred_[c] = v[r];
        vden_[c] = float(vnorm_.denormalise(v[r]));
      }
    }
  });
  GaeInput in;
  in.T = T_;
  in.C = E_ * N_;
  in.reward = reward_.data();
  in.value = vden_.data();
  in.last_value = last_value_.data();
  in.len = len_.data();
  in.end = end_.data();
  in.gamma = cfg_.gamma;
  in.lambda = cfg_.ppo_gae_lambda;
  compute_gae(in, adv_.data(), ret_.data());
  // The value normaliser takes the round's targets; advantages are normalised over the round.
  int64_t rows = 0;
  for (int s = 0; s < S; ++s)
    for (int i = 0; i < N_; ++i)
      if (live(order_[size_t(s)], i)) scratch_[size_t(rows++)] = ret_[size_t(order_[size_t(s)]) * size_t(N_) + size_t(i)];
  if (rows == 0) return;
  vnorm_.update(scratch_.data(), rows);
  double sv = 0;
  int64_t n = 0;
  for (int s = 0; s < S; ++s)
    for (int i = 0; i < N_; ++i) {
      if (!live(order_[size_t(s)], i)) continue;
      const size_t c = size_t(order_[size_t(s)]) * size_t(N_) + size_t(i);
      target_[c] = vnorm_.normalise(ret_[c]);
      scratch_[size_t(n++)] = adv_[c];
      sv += vden_[c];
    }
  mean_v_ = sv / double(rows);
  adv_stats_ = advantage_stats(scratch_.data(), rows);

  const int M = std::min(cfg_.ppo_minibatches, S);
  for (int e = 0; e < cfg_.ppo_epochs; ++e) {
    for (int s = S - 1; s > 0; --s) std::swap(order_[size_t(s)], order_[size_t(sample_rng_.below(uint32_t(s + 1)))]);
    for (int m = 0; m < M; ++m) {
      const int b0 = int(int64_t(S) * m / M), b1 = int(int64_t(S) * (m + 1) / M);
      const int32_t* steps = order_.data() + b0;
      const int count = b1 - b0;
      const auto& groups = nets_->network_groups();
      for (int g = 0; g < G; ++g) {
        int n = 0;  // the mean is over every live (agent of the type, step of the minibatch) row
        for (int i : groups[size_t(g)])
          for (int r = 0; r < count; ++r) n += live(steps[r], i) ? 1 : 0;
        live_rows_[size_t(g)] = n;
      }
      run_tasks_on_workers(pool_, int(update_tasks_.size()), [&](int t, int w) {
        const int task = update_tasks_[size_t(t)];
        if (task < 0)
          train_policy(-1 - task, steps, count);
        else
          train_value(task, steps, count, value_scratch_[size_t(w)]);
      });
      run_tasks(pool_, G, [&](int g) { step_type(g); });
      for (const TypeState& ts : types_) {
        ploss_ += ts.stats.policy / G;
        vloss_ += ts.stats.value / G;
        ent_ += ts.stats.entropy / G;
      }
      nets_->set_updates(nets_->updates() + 1);
      ++round_updates_;
    }
  }
}

LearnerLosses MappoLearner::round_losses() const {
  LearnerLosses l;
  const double nu = double(std::max<int64_t>(1, round_updates_));
  l.actor_loss = ploss_ / nu;
  l.critic_loss = vloss_ / nu;
  l.mean_q = mean_v_;
  l.updates = round_updates_;
  return l;
}

// ---------- checkpoint ----------

void MappoLearner::save_spec(SafetensorsWriter& w) const {
  w.set_metadata(std::string(sim::team_name(team())) + ".spec", team_spec_to_json(spec(), true));
}

void MappoLearner::check_spec(const SafetensorsFile& f, const std::string& path) const {
  const std::string side = sim::team_name(team());
  check_team_compatible(team_spec_from_json(f.metadata_value(side + ".spec"), path), spec(), path,
                        "this scenario (" + side + ")");
}

// ---------- init_from ----------

// The per-type tensors of entity networks fly any number of units
// (fit_policy_to), so a run at 7v7 can start where a 5v5 run ended. The Adam
// moments start afresh: they belong to the other run's optimisation, not to the
// networks.
void MappoLearner::warm_start(const WarmStartSetup&, const MessageCallback& msg) {
  if (cfg_.init_from.empty()) return;
  const std::string side = sim::team_name(team());
  auto fail = [&](const std::string& why) { throw ConfigError("config key 'init_from': " + why); };
  // A shipped policy (a relative path under assets/) not found from the working
  // directory is looked up in the source tree skyisle was built from, so the
  // recipes that start from one run from any directory, as --recipe does. Other
  // paths are the user's own and are read as given.
  std::string path = cfg_.init_from;
  std::error_code ec;
  if (path.rfind("assets/", 0) == 0 && !std::filesystem::exists(path, ec) &&
      std::filesystem::exists(std::filesystem::path(SKYISLE_SOURCE_DIR) / path, ec))
    path = (std::filesystem::path(SKYISLE_SOURCE_DIR) / path).string();
  LoadedPolicy lp;
  try {
    lp = load_policy(path, "red", 1);
  } catch (const CheckpointError& e) {
    fail(e.what());
  }
  if (lp.config.arch != Architecture::Entity)
    fail(lp.path + ": holds per-agent (arch=paper) networks; init_from needs entity networks");
  if (lp.config.hidden != cfg_.hidden || lp.config.entity_width != cfg_.entity_width)
    fail(lp.path + ": its networks have hidden " + std::to_string(lp.config.hidden) + ", entity_width " +
         std::to_string(lp.config.entity_width) + "; this run's " + std::to_string(cfg_.hidden) + ", " +
         std::to_string(cfg_.entity_width));
  const size_t source_units = lp.spec.agents.size();
  // The unit type of each of the source's groups (its log-std tensors are named by group).
  std::vector<sim::UavType> source_group_types;
  for (const auto& group : lp.nets->network_groups()) source_group_types.push_back(lp.spec.types[size_t(group.front())]);
  try {
    fit_policy_to(lp, spec(), "this scenario (" + side + ")");
  } catch (const CheckpointError& e) {
    fail(e.what());
  }
  SafetensorsFile f;
  try {
    f = SafetensorsFile::read(lp.path);
  } catch (const SafetensorsError& e) {
    fail(e.what());
  }
  bool log_std = false;
  for (size_t g = 0; g < types_.size(); ++g) {
    const int i = nets_->network_groups()[g].front();
    AgentNets& dst = nets_->nets(i);
    const AgentNets& src = lp.nets->nets(i);
    dst.actor->copy_params_from(*src.actor);
    dst.target_actor->copy_params_from(*src.actor);
    if (!lp.actors_only) {
      dst.critic->copy_params_from(*src.critic);
      dst.target_critic->copy_params_from(*src.critic);
    }
    nets_->share_from(i);
    const auto at = std::find(source_group_types.begin(), source_group_types.end(), spec().types[size_t(i)]);
    const std::string name = "red.mappo.type" + std::to_string(at - source_group_types.begin()) + ".log_std";
    if (f.contains(name)) {
      f.read_f32(name, {K_}, types_[g].log_std.data());
      log_std = true;
    }
  }
  if (!lp.actors_only && f.contains("red.mappo.value_norm")) {
    double vn[3];
    f.read_f64("red.mappo.value_norm", {3}, vn);
    vnorm_.set(vn);
  }
  if (msg)
    msg("init_from: red's networks start from " + lp.path + " (episode " + std::to_string(lp.episode) + ", " +
        std::to_string(source_units) + " units; " +
        (lp.actors_only ? std::string("actors only: value networks and log-std start afresh")
                        : std::string("actors, value networks") + (log_std ? ", log-std" : "") + " and value normaliser") +
        ")");
}

// Beside the MADDPG-named tensors (actors, value networks as critics, their Adam
// state): per type g "{side}.mappo.type{g}.log_std" and its Adam state, the value
// normaliser "{side}.mappo.value_norm" F64 [3] (count, mean, M2) and the RNGs.
void MappoLearner::save(SafetensorsWriter& w, bool) const {
  const std::string side = sim::team_name(team());
  add_team_tensors(w, side, *nets_, true);
  for (size_t g = 0; g < types_.size(); ++g) {
    const TypeState& ts = types_[g];
    const std::string p = side + ".mappo.type" + std::to_string(g);
    w.add_f32(p + ".log_std", {K_}, ts.log_std.data());
    w.add_f32(p + ".log_std_opt.m", {K_}, ts.opt.m());
    w.add_f32(p + ".log_std_opt.v", {K_}, ts.opt.v());
    const int64_t t = ts.opt.t();
    w.add_i64(p + ".log_std_opt.t", {1}, &t);
  }
  double vn[3];
  vnorm_.get(vn);
  w.add_f64(side + ".mappo.value_norm", {3}, vn);
  std::vector<const sim::Rng*> rngs;
  for (const auto& r : act_rng_) rngs.push_back(&r);
  rngs.push_back(&sample_rng_);
  save_rngs(w, side + ".rollout_rng", rngs);
}

void MappoLearner::load(const SafetensorsFile& f, bool) {
  const std::string side = sim::team_name(team());
  read_team_tensors(f, side, *nets_, true);
  for (size_t g = 0; g < types_.size(); ++g) {
    TypeState& ts = types_[g];
    const std::string p = side + ".mappo.type" + std::to_string(g);
    f.read_f32(p + ".log_std", {K_}, ts.log_std.data());
    f.read_f32(p + ".log_std_opt.m", {K_}, ts.opt.m());
    f.read_f32(p + ".log_std_opt.v", {K_}, ts.opt.v());
    int64_t t = 0;
    f.read_i64(p + ".log_std_opt.t", {1}, &t);
    ts.opt.set_t(t);
  }
  double vn[3];
  f.read_f64(side + ".mappo.value_norm", {3}, vn);
  vnorm_.set(vn);
  std::vector<sim::Rng*> rngs;
  for (auto& r : act_rng_) rngs.push_back(&r);
  rngs.push_back(&sample_rng_);
  load_rngs(f, side + ".rollout_rng", rngs);
}

}  // namespace skyisle::rl
