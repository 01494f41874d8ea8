// rl/maddpg.cpp — the MADDPG update (see maddpg.h for the equations).
#include "rl/maddpg.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "rl/gumbel_softmax.h"

namespace skyisle::rl {
namespace {

AdamConfig adam_config(float lr, float clip, ClipMode mode) {
  AdamConfig c;
  c.lr = lr;
  c.clip = clip > 0 ? mode : ClipMode::None;
  c.clip_norm = clip;
  return c;
}

std::vector<size_t> tensor_sizes(const Network& m) {
  std::vector<size_t> s;
  for (const MlpTensor& t : m.tensors()) s.push_back(t.size);
  return s;
}

// Discrete head blocks of an agent: [offset, size) after the continuous floats.
template <typename F>
void for_each_head(const AgentSpec& a, F&& f) {
  int off = a.continuous;
  for (int k : a.discrete_heads) {
    f(off, k);
    off += k;
  }
}

// Zero weights and bias of the last layer: the network's output starts at 0.
void zero_last_layer(Network& m) {
  const auto& t = m.tensors();
  for (size_t k = t.size() - 2; k < t.size(); ++k) std::fill_n(m.params() + t[k].offset, t[k].size, 0.0f);
}

}  // namespace

void add_expert_prior(const AgentSpec& a, const float* e, float logit, float* raw) {
  for (int c = 0; c < a.continuous; ++c) {
    const float v = e[c];
    raw[c] += v >= 1.0f ? kSaturatedPrior : v <= -1.0f ? -kSaturatedPrior : std::atanh(v);
  }
  for_each_head(a, [&](int off, int k) { raw[off + argmax(e + off, k)] += logit; });
}

namespace {

EntitySlots check_entity_unit(const EntityUnit& u, const AgentSpec& a, int i) {
  if (u.slots.size != a.obs_dim || u.heads.size != a.action_dim())
    throw std::invalid_argument("Maddpg: entity unit " + std::to_string(i) + " has " + std::to_string(u.slots.size) +
                                " observation floats and " + std::to_string(u.heads.size) +
                                " action floats, its agent " + std::to_string(a.obs_dim) + " and " +
                                std::to_string(a.action_dim()));
  return u.slots;
}

}  // namespace

EntityCriticShape entity_critic_shape(const std::vector<AgentSpec>& agents, const EntityTeam& team, int i,
                                      int critic_obs, int hidden, int width) {
  int total_obs = critic_obs, total_act = 0;
  std::vector<int> obs_off, act_off;
  for (const auto& a : agents) {
    obs_off.push_back(total_obs - critic_obs);
    act_off.push_back(total_act);
    total_obs += a.obs_dim;
    total_act += a.action_dim();
  }
  EntityCriticShape c;
  c.row = total_obs + total_act;
  c.obs_offset = obs_off[size_t(i)];
  c.obs = check_entity_unit(team.units[size_t(i)], agents[size_t(i)], i);
  c.act_offset = total_obs + act_off[size_t(i)];
  c.heads = team.units[size_t(i)].heads;
  for (int j = 0; j < int(agents.size()); ++j) {
    if (j == i) continue;
    const EntityUnit& u = team.units[size_t(j)];
    c.allies.push_back({obs_off[size_t(j)], u.slots.own_size, u.recon, total_obs + act_off[size_t(j)], u.heads});
  }
  c.radar_choices = team.radar_choices;
  c.jammer_choices = team.jammer_choices;
  c.hidden = hidden;
  c.width = width;
  return c;
}

Maddpg::Maddpg(std::vector<AgentSpec> agents, const MaddpgConfig& cfg, WorkerPool* pool, EntityTeam team)
    : agents_(std::move(agents)), cfg_(cfg), team_(std::move(team)), pool_(pool) {
  check_and_lay_out();
  build_groups();
  total_obs_ += cfg_.critic_obs;
  for (int i = 0; i < num_agents(); ++i) build_agent(i);
  for (int i = 0; i < num_agents(); ++i) all_agents_.push_back(i);
  if (cfg_.actors_only) {
    if (entity())
      for (const auto& g : groups_) share_from(g.front());
    return;
  }
  if (entity()) {
    // One set of tensors per type: the type's first agent's initialisation.
    for (const auto& g : groups_) {
      share_from(g.front());
      mean_grad_.emplace_back(std::max(nets_[size_t(g.front())]->actor->num_params(),
                                       nets_[size_t(g.front())]->critic->num_params()),
                              0.0f);
    }
  }
  const size_t B = size_t(cfg_.max_batch), D = size_t(critic_input());
  crit_in_.assign(B * D, 0.0f);
  crit_next_in_.assign(B * D, 0.0f);
}

// The configuration's checks and the agents' offsets in a replay row.
void Maddpg::check_and_lay_out() {
  if (agents_.empty()) throw std::invalid_argument("Maddpg: no agents");
  if (cfg_.max_batch < 1) throw std::invalid_argument("Maddpg: max_batch must be >= 1");
  for (const auto& a : agents_) {
    if (a.obs_dim <= 0 || a.action_dim() <= 0)
      throw std::invalid_argument("Maddpg: agent with empty observation or action");
    obs_off_.push_back(total_obs_);
    act_off_.push_back(total_act_);
    total_obs_ += a.obs_dim;
    total_act_ += a.action_dim();
  }
  if (cfg_.critic_obs < 0) throw std::invalid_argument("Maddpg: critic_obs must be >= 0");
  if (cfg_.residual_logit < 0) throw std::invalid_argument("Maddpg: residual_logit must be >= 0");
  if (residual())
    for (const auto& a : agents_)
      if (a.obs_dim <= a.action_dim())
        throw std::invalid_argument("Maddpg: residual actors need the expert's action vector (" +
                                    std::to_string(a.action_dim()) + " floats) after an observation, got obs_dim " +
                                    std::to_string(a.obs_dim));
  if (entity()) {
    if (residual()) throw std::invalid_argument("Maddpg: entity networks have no residual actors");
    if (team_.units.size() != agents_.size())
      throw std::invalid_argument("Maddpg: entity networks need one EntityUnit per agent (" +
                                  std::to_string(team_.units.size()) + " for " + std::to_string(agents_.size()) +
                                  " agents)");
    if (cfg_.update_agents < 0) throw std::invalid_argument("Maddpg: update_agents must be >= 0");
  }
}

// network_groups(): each agent alone (the paper's), or one group per unit type
// (entity networks), in agent order: fighters before recon when both are present.
void Maddpg::build_groups() {
  if (entity()) {
    for (bool recon : {false, true}) {
      std::vector<int> g;
      for (int i = 0; i < num_agents(); ++i)
        if (team_.units[size_t(i)].recon == recon) g.push_back(i);
      if (!g.empty()) groups_.push_back(std::move(g));
    }
    chosen_.resize(groups_.size());
    for (auto& c : chosen_) c.reserve(agents_.size());
    chosen_all_.reserve(agents_.size());
  } else {
    for (int i = 0; i < num_agents(); ++i) groups_.push_back({i});
  }
  group_of_.resize(agents_.size());
  for (size_t g = 0; g < groups_.size(); ++g)
    for (int i : groups_[g]) group_of_[size_t(i)] = int(g);
}

// Agent i's four networks (initialised from its own seed), optimisers, rng and
// update workspace at max_batch.
void Maddpg::build_agent(int i) {
  const AgentSpec& a = agents_[size_t(i)];
  const int D = critic_input();
  const size_t B = size_t(cfg_.max_batch);
  auto n = std::make_unique<AgentNets>();
  if (cfg_.actors_only) {
    // Initialised as the full networks' actor is (the same stream), so an
    // actors-only copy of a fresh Maddpg acts as that Maddpg does.
    if (entity())
      n->actor = std::make_unique<EntityActor>(
          EntityActorShape{check_entity_unit(team_.units[size_t(i)], a, i), team_.units[size_t(i)].heads, cfg_.hidden,
                           cfg_.entity_width},
          cfg_.max_batch);
    else
      n->actor = std::make_unique<Mlp>(MlpShape{a.obs_dim, {cfg_.hidden, cfg_.hidden}, a.action_dim()}, cfg_.max_batch);
    sim::Rng init_rng(sim::mix_seed(cfg_.seed, uint64_t(3 * i)));
    n->actor->init(init_rng);
    if (residual()) zero_last_layer(*n->actor);
    n->rng = sim::Rng(sim::mix_seed(cfg_.seed, uint64_t(3 * i + 1)));
    nets_.push_back(std::move(n));
    work_.emplace_back();
    if (residual()) forward_out_.emplace_back(size_t(cfg_.max_batch) * size_t(a.action_dim()), 0.0f);
    return;
  }
  if (entity()) {
    const EntityActorShape as{check_entity_unit(team_.units[size_t(i)], a, i), team_.units[size_t(i)].heads,
                              cfg_.hidden, cfg_.entity_width};
    n->actor = std::make_unique<EntityActor>(as, cfg_.max_batch);
    n->target_actor = std::make_unique<EntityActor>(as, cfg_.max_batch, true);
    const EntityCriticShape cs =
        entity_critic_shape(agents_, team_, i, cfg_.critic_obs, cfg_.hidden, cfg_.entity_width);
    n->critic = std::make_unique<EntityCritic>(cs, cfg_.max_batch);
    n->target_critic = std::make_unique<EntityCritic>(cs, cfg_.max_batch, true);
  } else {
    // Critics read crit_in_ in place and need input gradients only for one
    // agent's actions (dQ/da_i): lean networks, whose workspace does not grow with D.
    int widest_action = 0;
    for (const auto& b : agents_) widest_action = std::max(widest_action, b.action_dim());
    const std::vector<int> hidden = {cfg_.hidden, cfg_.hidden};
    n->actor = std::make_unique<Mlp>(MlpShape{a.obs_dim, hidden, a.action_dim()}, cfg_.max_batch);
    n->critic = std::make_unique<Mlp>(MlpShape{D, hidden, 1}, cfg_.max_batch, widest_action);
    n->target_actor = std::make_unique<Mlp>(MlpShape{a.obs_dim, hidden, a.action_dim()}, cfg_.max_batch);
    n->target_critic = std::make_unique<Mlp>(MlpShape{D, hidden, 1}, cfg_.max_batch, 0);
  }
  // Independent streams per agent and network, all derived from one seed.
  sim::Rng init_rng(sim::mix_seed(cfg_.seed, uint64_t(3 * i)));
  n->actor->init(init_rng);
  n->critic->init(init_rng);
  if (residual()) zero_last_layer(*n->actor);  // the policy starts as the expert
  n->target_actor->copy_params_from(*n->actor);
  n->target_critic->copy_params_from(*n->critic);
  n->actor_opt = Adam(n->actor->num_params(), adam_config(cfg_.actor_lr, cfg_.grad_clip, cfg_.clip_mode));
  n->critic_opt = Adam(n->critic->num_params(), adam_config(cfg_.critic_lr, cfg_.grad_clip, cfg_.clip_mode));
  if (cfg_.clip_mode == ClipMode::PerTensor) {
    n->actor_opt.set_segments(tensor_sizes(*n->actor));
    n->critic_opt.set_segments(tensor_sizes(*n->critic));
  }
  n->rng = sim::Rng(sim::mix_seed(cfg_.seed, uint64_t(3 * i + 1)));
  nets_.push_back(std::move(n));

  AgentWork w;
  const size_t A = size_t(a.action_dim());
  w.obs.assign(B * size_t(a.obs_dim), 0.0f);
  w.next_obs.assign(B * size_t(a.obs_dim), 0.0f);
  if (entity())
    w.own_act.assign(B * A, 0.0f);
  else
    w.act_in.assign(B * size_t(D), 0.0f);
  w.raw.assign(B * A, 0.0f);
  if (residual()) w.total.assign(B * A, 0.0f);
  w.soft.assign(B * A, 0.0f);
  w.d_raw.assign(B * A, 0.0f);
  w.dq.assign(B, 0.0f);
  w.td.assign(B, 0.0f);
  work_.push_back(std::move(w));
  if (residual()) forward_out_.emplace_back(B * A, 0.0f);
}

void Maddpg::share_from(int from) {
  if (!entity()) throw std::logic_error("Maddpg::share_from: only entity networks share tensors");
  const AgentNets& src = *nets_[size_t(from)];
  for (int i : type_group(from)) {
    if (i == from) continue;
    AgentNets& n = *nets_[size_t(i)];
    n.actor->copy_params_from(*src.actor);
    if (cfg_.actors_only) continue;
    n.critic->copy_params_from(*src.critic);
    n.target_actor->copy_params_from(*src.target_actor);
    n.target_critic->copy_params_from(*src.target_critic);
    n.actor_opt = src.actor_opt;
    n.critic_opt = src.critic_opt;
  }
}

Maddpg::~Maddpg() = default;

const float* Maddpg::actor_forward(int i, const float* obs, int B) {
  const float* raw = nets_[size_t(i)]->actor->forward(obs, B);
  if (!residual()) return raw;
  const AgentSpec& a = agents_[size_t(i)];
  const int A = a.action_dim(), O = a.obs_dim;
  float* out = forward_out_[size_t(i)].data();
  std::copy_n(raw, size_t(B) * A, out);
  for (int r = 0; r < B; ++r)
    add_expert_prior(a, obs + size_t(r) * O + (O - A), cfg_.residual_logit, out + size_t(r) * A);
  return out;
}

void Maddpg::refuse_actors_only(const char* what) const {
  if (cfg_.actors_only)
    throw std::logic_error(std::string("Maddpg::") + what + ": these networks are actors only (no critics to train)");
}

void Maddpg::sync_targets() {
  refuse_actors_only("sync_targets");
  for (auto& n : nets_) {
    n->target_actor->copy_params_from(*n->actor);
    n->target_critic->copy_params_from(*n->critic);
  }
}

double Maddpg::update_macs(int B) const {
  if (entity()) return 0;  // not modelled for entity networks (their passes are many small GEMMs)
  auto layer_sum = [](const std::vector<int>& d, int from) {
    double s = 0;
    for (size_t l = size_t(from); l + 1 < d.size(); ++l) s += double(d[l]) * d[l + 1];
    return s;
  };
  const int H = cfg_.hidden, D = critic_input();
  const std::vector<int> critic = {D, H, H, 1};
  double macs = 0;
  for (const AgentSpec& a : agents_) {
    const std::vector<int> actor = {a.obs_dim, H, H, a.action_dim()};
    const double c_all = layer_sum(critic, 0), c_hidden = layer_sum(critic, 1);
    const double a_all = layer_sum(actor, 0), a_hidden = layer_sum(actor, 1);
    macs += a_all;                                   // target actor forward
    macs += c_all;                                   // target critic forward
    macs += c_all + c_all + c_hidden;                // critic forward, dW, dX of hidden layers
    macs += c_all + c_hidden + double(a.action_dim()) * H;  // actor-loss critic pass, dQ/d(a_i)
    macs += a_all + a_all + a_hidden;                // actor forward, dW, dX of hidden layers
  }
  return macs * B;
}

void Maddpg::target_pass(int j, const MaddpgBatch& b) {
  const AgentSpec& a = agents_[size_t(j)];
  AgentWork& w = work_[size_t(j)];
  const int B = b.size, O = a.obs_dim, A = a.action_dim(), D = critic_input();
  const int oo = obs_off_[size_t(j)], ao = act_off_[size_t(j)];
  for (int r = 0; r < B; ++r) {
    const float* o = b.obs + size_t(r) * total_obs_ + oo;
    const float* on = b.next_obs + size_t(r) * total_obs_ + oo;
    const float* ac = b.actions + size_t(r) * total_act_ + ao;
    std::memcpy(w.obs.data() + size_t(r) * O, o, sizeof(float) * size_t(O));
    std::memcpy(w.next_obs.data() + size_t(r) * O, on, sizeof(float) * size_t(O));
    std::memcpy(crit_in_.data() + size_t(r) * D + oo, o, sizeof(float) * size_t(O));
    std::memcpy(crit_in_.data() + size_t(r) * D + total_obs_ + ao, ac, sizeof(float) * size_t(A));
    std::memcpy(crit_next_in_.data() + size_t(r) * D + oo, on, sizeof(float) * size_t(O));
  }
  if (j == 0 && cfg_.critic_obs > 0) {
    // The critic-only block (after every agent's observation); task 0 copies it.
    const int xo = total_obs_ - cfg_.critic_obs, X = cfg_.critic_obs;
    for (int r = 0; r < B; ++r) {
      std::memcpy(crit_in_.data() + size_t(r) * D + xo, b.obs + size_t(r) * total_obs_ + xo, sizeof(float) * size_t(X));
      std::memcpy(crit_next_in_.data() + size_t(r) * D + xo, b.next_obs + size_t(r) * total_obs_ + xo,
                  sizeof(float) * size_t(X));
    }
  }
  // a'_j = mu'_j(o'_j), deterministic: tanh | one-hot argmax.
  const float* raw = nets_[size_t(j)]->target_actor->forward(w.next_obs.data(), B);
  if (residual()) {
    // The expert's action at o'_j (the tail of the stored next observation).
    const int O = a.obs_dim;
    std::copy_n(raw, size_t(B) * A, w.total.data());
    for (int r = 0; r < B; ++r)
      add_expert_prior(a, w.next_obs.data() + size_t(r) * O + (O - A), cfg_.residual_logit,
                       w.total.data() + size_t(r) * A);
    raw = w.total.data();
  }
  for (int r = 0; r < B; ++r) {
    const float* x = raw + size_t(r) * A;
    float* y = crit_next_in_.data() + size_t(r) * D + total_obs_ + ao;
    for (int c = 0; c < a.continuous; ++c) y[c] = std::tanh(x[c]);
    for_each_head(a, [&](int off, int k) {
      int m = argmax(x + off, k);
      std::fill(y + off, y + off + k, 0.0f);
      y[off + m] = 1.0f;
    });
  }
}

void Maddpg::critic_gradients(int i, const MaddpgBatch& b) {
  AgentNets& n = *nets_[size_t(i)];
  AgentWork& w = work_[size_t(i)];
  const int B = b.size, N = num_agents();
  const float invB = 1.0f / float(B);
  // y = R^(m) + gamma^m Q'(o', a'), weighted MSE.
  const float* qn = n.target_critic->forward_in_place(crit_next_in_.data(), B);
  for (int r = 0; r < B; ++r) w.td[size_t(r)] = b.returns[size_t(r) * N + i] + b.discount[r] * qn[r];
  n.critic->zero_grad();
  const float* q = n.critic->forward_in_place(crit_in_.data(), B);
  double closs = 0, qsum = 0;
  for (int r = 0; r < B; ++r) {
    const float wt = b.weights ? b.weights[r] : 1.0f;
    const float delta = w.td[size_t(r)] - q[r];  // y - Q
    w.td[size_t(r)] = delta;
    closs += double(wt) * double(delta) * double(delta);
    qsum += q[r];
    w.dq[size_t(r)] = -2.0f * wt * delta * invB;  // d/dQ of mean w (Q - y)^2
  }
  // The critic's input is data (observations and stored actions): no dL/dInput.
  n.critic->backward(w.dq.data(), B, true, false);
  w.critic_loss = closs / B;
  w.mean_q = qsum / B;
}

void Maddpg::actor_gradients(int i, const MaddpgBatch& b) {
  const AgentSpec& a = agents_[size_t(i)];
  AgentNets& n = *nets_[size_t(i)];
  AgentWork& w = work_[size_t(i)];
  const int B = b.size, A = a.action_dim(), D = critic_input();
  const int ao = act_off_[size_t(i)];
  const float invB = 1.0f / float(B);
  // -Q_i(o, a_1..mu_i(o_i)..a_N) + logit regulariser.
  const float* raw = n.actor->forward(w.obs.data(), B);
  std::memcpy(w.raw.data(), raw, sizeof(float) * size_t(B) * A);
  // Residual actors: the action comes from raw + prior (a constant: same gradient).
  const float* logits = w.raw.data();
  if (residual()) {
    const int O = a.obs_dim;
    std::memcpy(w.total.data(), raw, sizeof(float) * size_t(B) * A);
    for (int r = 0; r < B; ++r)
      add_expert_prior(a, w.obs.data() + size_t(r) * O + (O - A), cfg_.residual_logit, w.total.data() + size_t(r) * A);
    logits = w.total.data();
  }
  tanh_forward(logits, B, a.continuous, A, w.soft.data(), A);
  for_each_head(a, [&](int off, int k) {
    gumbel_softmax_sample(logits + off, B, k, A, cfg_.temperature, n.rng, w.soft.data() + off, A);
  });
  // The critic's input with a_i = mu_i(o_i): a copy of the row (paper critics), or
  // the row plus a_i beside it (entity critics read the agent's action from there).
  float* act_rows = entity() ? w.own_act.data() : w.act_in.data();
  const int act_stride = entity() ? A : D;
  if (!entity()) std::memcpy(w.act_in.data(), crit_in_.data(), sizeof(float) * size_t(B) * D);
  for (int r = 0; r < B; ++r) {
    float* dst = act_rows + size_t(r) * act_stride + (entity() ? 0 : total_obs_ + ao);
    const float* s = w.soft.data() + size_t(r) * A;
    std::memcpy(dst, s, sizeof(float) * size_t(a.continuous));
    // Straight-through: the critic sees the one-hot the environment would execute.
    for_each_head(a, [&](int off, int k) {
      int m = argmax(s + off, k);
      std::fill(dst + off, dst + off + k, 0.0f);
      dst[off + m] = 1.0f;
    });
  }
  const float* qa = entity() ? static_cast<EntityCritic&>(*n.critic).forward_with_action(crit_in_.data(), act_rows, B)
                             : n.critic->forward_in_place(w.act_in.data(), B);
  double aloss = 0;
  for (int r = 0; r < B; ++r) {
    aloss -= qa[r];
    w.dq[size_t(r)] = -invB;
  }
  // dQ/d(a_i) only: the columns of this agent's actions in the critic input.
  const float* din = n.critic->input_grad_range(w.dq.data(), B, total_obs_ + ao, A);
  tanh_backward(w.soft.data(), din, B, a.continuous, A, w.d_raw.data(), A, false);
  for_each_head(a, [&](int off, int k) {
    softmax_backward(w.soft.data() + off, din + off, B, k, A, cfg_.temperature, w.d_raw.data() + off, A, false);
  });
  if (cfg_.logit_reg > 0)
    logit_regulariser(w.raw.data(), B, A, A, cfg_.logit_reg, w.d_raw.data(), A);
  n.actor->zero_grad();
  // The actor's input is data (the observation): no dL/dInput.
  n.actor->backward(w.d_raw.data(), B, true, false);
  w.actor_loss = aloss / B;
}

void Maddpg::update_agent(int i, const MaddpgBatch& b) {
  AgentNets& n = *nets_[size_t(i)];
  critic_gradients(i, b);
  n.critic_opt.step(n.critic->params(), n.critic->grads());
  // The actor loss uses the critic after its step (public MADDPG code: q_train, then p_train).
  actor_gradients(i, b);
  n.actor_opt.step(n.actor->params(), n.actor->grads());
  // theta' <- tau theta + (1 - tau) theta'
  n.target_actor->soft_update_from(*n.actor, cfg_.tau);
  n.target_critic->soft_update_from(*n.critic, cfg_.tau);
}

void Maddpg::check_batch(const MaddpgBatch& b) const {
  refuse_actors_only("update");
  if (b.size < 1 || b.size > cfg_.max_batch)
    throw std::invalid_argument("Maddpg::update: batch size " + std::to_string(b.size) +
                                " outside [1, " + std::to_string(cfg_.max_batch) + "]");
  if (!b.obs || !b.actions || !b.returns || !b.next_obs || !b.discount)
    throw std::invalid_argument("Maddpg::update: batch is missing a buffer");
}

void Maddpg::compute_gradients(const MaddpgBatch& b) {
  check_batch(b);
  for (int j = 0; j < num_agents(); ++j) target_pass(j, b);
  for (int i = 0; i < num_agents(); ++i) {
    critic_gradients(i, b);
    actor_gradients(i, b);
  }
}

// One Adam step of group g's shared critic (or actor) on the mean of the chosen
// agents' gradients, copied to every agent of the group.
void Maddpg::step_shared(int g, bool actor) {
  const std::vector<int>& chosen = chosen_[size_t(g)];
  AgentNets& rep = *nets_[size_t(groups_[size_t(g)].front())];
  Network& net = actor ? *rep.actor : *rep.critic;
  const size_t P = net.num_params();
  float* mean = mean_grad_[size_t(g)].data();
  std::fill_n(mean, P, 0.0f);
  const float inv = 1.0f / float(chosen.size());
  for (int i : chosen) {
    const float* gi = actor ? nets_[size_t(i)]->actor->grads() : nets_[size_t(i)]->critic->grads();
    for (size_t k = 0; k < P; ++k) mean[k] += inv * gi[k];
  }
  (actor ? rep.actor_opt : rep.critic_opt).step(net.params(), mean);
  for (int i : groups_[size_t(g)])
    if (nets_[size_t(i)].get() != &rep) (actor ? *nets_[size_t(i)]->actor : *nets_[size_t(i)]->critic).copy_params_from(net);
}

UpdateStats Maddpg::update_shared(const MaddpgBatch& b, float* priority_out) {
  const int N = num_agents(), G = int(groups_.size());
  // The agents of each type whose gradients this update computes.
  chosen_all_.clear();
  for (int g = 0; g < G; ++g) {
    std::vector<int>& c = chosen_[size_t(g)];
    const std::vector<int>& all = groups_[size_t(g)];
    c.assign(all.begin(), all.end());
    const int k = cfg_.update_agents;
    if (k > 0 && k < int(c.size())) {
      // Partial Fisher-Yates with the type's first agent's rng (checkpointed).
      sim::Rng& rng = nets_[size_t(all.front())]->rng;
      for (int t = 0; t < k; ++t) std::swap(c[size_t(t)], c[size_t(t) + rng.below(uint32_t(c.size()) - uint32_t(t))]);
      c.resize(size_t(k));
      std::sort(c.begin(), c.end());
    }
    chosen_all_.insert(chosen_all_.end(), c.begin(), c.end());
  }
  const int C = int(chosen_all_.size());
  auto pass = [&](int j) { target_pass(j, b); };
  auto critic = [&](int t) { critic_gradients(chosen_all_[size_t(t)], b); };
  auto actor = [&](int t) { actor_gradients(chosen_all_[size_t(t)], b); };
  auto run = [&](int n, auto& f) {
    if (pool_)
      pool_->parallel_for(n, f);
    else
      for (int t = 0; t < n; ++t) f(t);
  };
  run(N, pass);
  run(C, critic);
  for (int g = 0; g < G; ++g) step_shared(g, false);
  // The actor loss uses the critic after its step (as update_agent does).
  run(C, actor);
  for (int g = 0; g < G; ++g) step_shared(g, true);
  for (int g = 0; g < G; ++g) {
    const std::vector<int>& all = groups_[size_t(g)];
    AgentNets& rep = *nets_[size_t(all.front())];
    rep.target_actor->soft_update_from(*rep.actor, cfg_.tau);
    rep.target_critic->soft_update_from(*rep.critic, cfg_.tau);
    for (size_t k = 1; k < all.size(); ++k) {
      nets_[size_t(all[k])]->target_actor->copy_params_from(*rep.target_actor);
      nets_[size_t(all[k])]->target_critic->copy_params_from(*rep.target_critic);
    }
  }
  return finish_update(chosen_all_, b.size, priority_out);
}

UpdateStats Maddpg::update(const MaddpgBatch& b, float* priority_out) {
  check_batch(b);
  if (entity()) return update_shared(b, priority_out);
  const int N = num_agents();
  auto pass = [&](int j) { target_pass(j, b); };
  auto upd = [&](int i) { update_agent(i, b); };
  if (pool_) {
    pool_->parallel_for(N, pass);
    pool_->parallel_for(N, upd);
  } else {
    for (int j = 0; j < N; ++j) pass(j);
    for (int i = 0; i < N; ++i) upd(i);
  }
  return finish_update(all_agents_, b.size, priority_out);
}

UpdateStats Maddpg::finish_update(const std::vector<int>& updated, int B, float* priority_out) {
  const int C = int(updated.size());
  UpdateStats s;
  for (int i : updated) {
    s.critic_loss += work_[size_t(i)].critic_loss / C;
    s.actor_loss += work_[size_t(i)].actor_loss / C;
    s.mean_q += work_[size_t(i)].mean_q / C;
  }
  // The timestep's new priority from the TD errors of the agents updated (mean or max).
  double psum = 0;
  for (int r = 0; r < B; ++r) {
    float p = 0;
    for (int i : updated) {
      float d = std::fabs(work_[size_t(i)].td[size_t(r)]);
      p = cfg_.priority == PriorityMode::Max ? std::max(p, d) : p + d / float(C);
    }
    if (priority_out) priority_out[r] = p;
    psum += p;
  }
  s.mean_abs_td = psum / B;
  ++updates_;
  return s;
}

}  // namespace skyisle::rl
