// rl/behaviour_cloning.cpp — see behaviour_cloning.h.
#include "rl/behaviour_cloning.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "rl/adam.h"
#include "rl/gumbel_softmax.h"
#include "sim/world/episode.h"

namespace skyisle::rl {

const char* head_kind_name(int kind) {
  static const char* names[kHeadKinds] = {"radar", "jammer", "attack"};
  return kind >= 0 && kind < kHeadKinds ? names[kind] : "?";
}

void append_demonstrations(Demonstrations& into, const Demonstrations& more) {
  if (into.obs.empty()) {
    into = more;
    return;
  }
  for (size_t u = 0; u < into.obs.size() && u < more.obs.size(); ++u) {
    into.obs[u].insert(into.obs[u].end(), more.obs[u].begin(), more.obs[u].end());
    into.target[u].insert(into.target[u].end(), more.target[u].begin(), more.target[u].end());
    into.labels[u].insert(into.labels[u].end(), more.labels[u].begin(), more.labels[u].end());
  }
  into.episodes_run += more.episodes_run;
  into.episodes_kept += more.episodes_kept;
  into.steps += more.steps;
}

namespace {

// Red's side of a demonstration episode, flown through sim::run_episode: it
// records each step's observations, the teacher's actions as labels and which
// units are alive, and (DAgger) lets a share of the units fly the driver
// instead of the teacher.
class DemoRecorder final : public sim::Policy {
 public:
  DemoRecorder(const TeamSpec& spec, sim::Policy& teacher, sim::Policy* driver, double teacher_share,
               sim::Rng& mix_rng, int tot_obs, int tot_act, int total_uavs, bool opponent_obs)
      : spec_(spec), teacher_(teacher), driver_(driver), teacher_share_(teacher_share), mix_rng_(mix_rng),
        tot_obs_(tot_obs), tot_act_(tot_act), opponent_obs_(opponent_obs), driven_(size_t(total_uavs)) {}
  // One row: every red unit's observation, then (opponent_obs) every blue unit's.
  void write_obs(const sim::Arena& arena, float* o) const {
    observe_team(arena, 0, o);
    if (opponent_obs_) observe_team(arena, 1, o + team_obs_size(arena, 0));
  }
  const char* name() const override { return "demonstration"; }
  void begin_episode(uint64_t arena_seed) {
    arena_seed_ = arena_seed;
    obs.clear();
    act_labels.clear();
    alive.clear();
    rewards.clear();
  }
  void reset(const sim::Arena& arena, int team, uint64_t seed) override {
    teacher_.reset(arena, team, seed);
    if (driver_) driver_->reset(arena, team, sim::mix_seed(arena_seed_, 3));
  }
  void act(const sim::Arena& arena, int team, std::span<sim::UavAction> out) override {
    const int N = int(spec_.agents.size());
    const size_t o0 = obs.size(), a0 = act_labels.size();
    obs.resize(o0 + size_t(tot_obs_));
    act_labels.resize(a0 + size_t(tot_act_));
    float* a = act_labels.data() + a0;
    write_obs(arena, obs.data() + o0);
    teacher_.act(arena, team, out);
    for (int u = 0; u < N; ++u) {
      from_uav_action(spec_.heads[size_t(u)], out[size_t(u)], a);
      a += spec_.agents[size_t(u)].action_dim();
      alive.push_back(arena.state().uav(team, u).alive ? 1 : 0);
    }
    if (driver_) {
      // DAgger: the labels above are the teacher's; some units fly the driver.
      std::span<sim::UavAction> mine(driven_);
      driver_->act(arena, team, mine.subspan(0, size_t(N)));
      for (int u = 0; u < N; ++u)
        if (!(mix_rng_.uniform() < teacher_share_)) out[size_t(u)] = driven_[size_t(u)];
    }
  }
  // One episode, buffered so it can be dropped when its success is too low.
  std::vector<float> obs, act_labels, rewards;
  std::vector<uint8_t> alive;

 private:
  const TeamSpec& spec_;
  sim::Policy& teacher_;
  sim::Policy* driver_;
  double teacher_share_;
  sim::Rng& mix_rng_;
  int tot_obs_, tot_act_;
  bool opponent_obs_;
  uint64_t arena_seed_ = 0;
  std::vector<sim::UavAction> driven_;
};

}  // namespace

Demonstrations collect_demonstrations(const sim::Scenario& s, sim::Policy& teacher, sim::Policy& blue,
                                      const DemoOptions& opt, PrioritizedReplay* replay) {
  sim::Arena arena(s);
  Demonstrations d;
  d.spec = make_team_spec(arena, 0);
  const int N = int(d.spec.agents.size());
  d.obs.resize(size_t(N));
  d.target.resize(size_t(N));
  d.labels.resize(size_t(N));
  int tot_obs = 0, tot_act = 0;
  for (const auto& a : d.spec.agents) {
    tot_obs += a.obs_dim;
    tot_act += a.action_dim();
  }
  if (opt.opponent_obs) tot_obs += team_obs_size(arena, 1);
  sim::Rng mix_rng(sim::mix_seed(opt.seed, 0xda66e7));
  DemoRecorder rec(d.spec, teacher, opt.driver, opt.teacher_share, mix_rng, tot_obs, tot_act, arena.num_uavs(),
                   opt.opponent_obs);
  std::vector<float> final_obs(static_cast<size_t>(tot_obs));
  // Rewards of red's units after every step.
  const sim::EpisodeObserver observer = [&](const sim::Arena& a, int step, std::span<const sim::UavAction>) {
    if (step == 0) return;
    for (int u = 0; u < N; ++u) rec.rewards.push_back(a.state().reward[size_t(a.state().slot(0, u))]);
  };
  for (int e = 0; e < opt.episodes; ++e) {
    // Demonstration seeds (their own derivation, kept so that runs reproduce):
    // arena mix_seed(S, e), teacher mix_seed(arena, 1), blue mix_seed(arena, 2),
    // DAgger driver mix_seed(arena, 3).
    sim::EpisodeSeeds seeds;
    seeds.arena = sim::mix_seed(opt.seed, uint64_t(e));
    seeds.red = sim::mix_seed(seeds.arena, 1);
    seeds.blue = sim::mix_seed(seeds.arena, 2);
    rec.begin_episode(seeds.arena);
    sim::run_episode(arena, rec, blue, seeds, observer);
    const int steps = int(rec.alive.size()) / std::max(N, 1);
    const std::vector<float>& ep_obs = rec.obs;
    const std::vector<float>& ep_act = rec.act_labels;
    const std::vector<float>& ep_rew = rec.rewards;
    const std::vector<uint8_t>& ep_alive = rec.alive;
    d.episodes_run++;
    sim::EpisodeMetrics m = arena.metrics(0);
    double success = m.outcome == sim::Outcome::Loss ? 0.0 : m.preservation;
    if (success + 1e-12 < opt.min_success) continue;
    d.episodes_kept++;
    d.steps += steps;
    rec.write_obs(arena, final_obs.data());
    for (int t = 0; t < steps; ++t) {
      const float* o = ep_obs.data() + size_t(t) * tot_obs;
      const float* a = ep_act.data() + size_t(t) * tot_act;
      for (int u = 0; u < N; ++u) {
        const AgentSpec& sp = d.spec.agents[size_t(u)];
        const HeadLayout& h = d.spec.heads[size_t(u)];
        if (ep_alive[size_t(t) * N + u]) {
          d.obs[size_t(u)].insert(d.obs[size_t(u)].end(), o, o + sp.obs_dim);
          d.target[size_t(u)].insert(d.target[size_t(u)].end(), a, a + sp.action_dim());
          for (int k = 0; k < h.num_discrete; ++k)
            d.labels[size_t(u)].push_back(argmax(a + h.discrete[size_t(k)].offset, h.discrete[size_t(k)].size));
        }
        o += sp.obs_dim;
        a += sp.action_dim();
      }
      if (replay) {
        bool last = t + 1 == steps;
        const sim::WorldState& ws = arena.state();
        replay->add(0, ep_obs.data() + size_t(t) * tot_obs, ep_act.data() + size_t(t) * tot_act,
                    ep_rew.data() + size_t(t) * N, last && ws.terminated, last && !ws.terminated && ws.truncated,
                    last ? final_obs.data() : nullptr);
      }
    }
  }
  return d;
}

void imitation_scores(Maddpg& m, const Demonstrations& d, double* accuracy, double* mse,
                      double* head_accuracy) {
  int64_t hits = 0, count = 0;
  int64_t khits[kHeadKinds] = {0, 0, 0}, kcount[kHeadKinds] = {0, 0, 0};
  double se = 0;
  int64_t cn = 0;
  const int N = int(d.spec.agents.size());
  for (int u = 0; u < N; ++u) {
    const AgentSpec& sp = d.spec.agents[size_t(u)];
    const HeadLayout& h = d.spec.heads[size_t(u)];
    const size_t S = d.samples(u);
    const int A = sp.action_dim();
    for (size_t s0 = 0; s0 < S; s0 += size_t(m.config().max_batch)) {
      int B = int(std::min(S - s0, size_t(m.config().max_batch)));
      const float* raw = m.actor_forward(u, d.obs[size_t(u)].data() + s0 * size_t(sp.obs_dim), B);
      for (int r = 0; r < B; ++r) {
        const float* x = raw + size_t(r) * A;
        const float* t = d.target[size_t(u)].data() + (s0 + size_t(r)) * size_t(A);
        for (int c = 0; c < h.continuous; ++c) {
          double e = std::tanh(x[c]) - t[c];
          se += e * e;
          ++cn;
        }
        for (int k = 0; k < h.num_discrete; ++k) {
          const HeadBlock& b = h.discrete[size_t(k)];
          const bool hit =
              argmax(x + b.offset, b.size) == d.labels[size_t(u)][(s0 + size_t(r)) * size_t(h.num_discrete) + size_t(k)];
          const int kind = b.offset == h.radar.offset ? 0 : (b.offset == h.jammer.offset ? 1 : 2);
          hits += hit;
          ++count;
          khits[kind] += hit;
          ++kcount[kind];
        }
      }
    }
  }
  if (accuracy) *accuracy = count ? double(hits) / double(count) : 0.0;
  if (mse) *mse = cn ? se / double(cn) : 0.0;
  if (head_accuracy)
    for (int k = 0; k < kHeadKinds; ++k)
      head_accuracy[k] = kcount[k] ? double(khits[k]) / double(kcount[k]) : -1.0;
}

double bc_loss_gradient(Network& net, const HeadLayout& h, int A, const float* obs, const float* target,
                        const int* labels, int b, float* yb, float* db, int* col) {
  const float* raw = net.forward(obs, b);
  std::fill(db, db + size_t(b) * A, 0.0f);
  // MSE on the tanh commands (scaled by the continuous width so the mean is per row:
  // the gradient is that of continuous * mean, and so is the returned loss).
  tanh_forward(raw, b, h.continuous, A, yb, A);
  double l = double(h.continuous) * mse_loss(yb, target, b, h.continuous, A, A, db, A, float(h.continuous));
  // db holds dL/dy in its continuous columns; chain through tanh: dy/dx = 1 - y^2.
  for (int r = 0; r < b; ++r)
    for (int c = 0; c < h.continuous; ++c) {
      const float y = yb[size_t(r) * A + c];
      db[size_t(r) * A + c] *= 1.0f - y * y;
    }
  for (int k = 0; k < h.num_discrete; ++k) {
    const HeadBlock& hb = h.discrete[size_t(k)];
    for (int r = 0; r < b; ++r) col[size_t(r)] = labels[size_t(r) * size_t(h.num_discrete) + size_t(k)];
    l += softmax_cross_entropy(raw + hb.offset, col, b, hb.size, A, db + hb.offset, A, 1.0f, false);
  }
  net.zero_grad();
  net.backward(db, b, true, /*need_input_grad=*/false);  // an actor's input is data
  return l;
}

BcRegulariser::BcRegulariser(Demonstrations d, const Maddpg& m, int batch, float lr, uint64_t seed,
                             size_t own_capacity, double own_share)
    : d_(std::move(d)),
      own_cap_(own_capacity),
      own_share_(own_share),
      batch_(std::min(batch, m.config().max_batch)),
      rng_(sim::mix_seed(seed, 0xb7e9)) {
  const int N = int(d_.spec.agents.size());
  if (N != m.num_agents()) throw std::invalid_argument("BcRegulariser: demonstrations and networks differ");
  own_.spec = d_.spec;
  own_.obs.resize(size_t(N));
  own_.target.resize(size_t(N));
  own_.labels.resize(size_t(N));
  own_next_.assign(size_t(N), 0);
  own_count_.assign(size_t(N), 0);
  for (int u = 0; u < N && own_cap_ > 0; ++u) {
    own_.obs[size_t(u)].assign(own_cap_ * size_t(d_.spec.agents[size_t(u)].obs_dim), 0.0f);
    own_.target[size_t(u)].assign(own_cap_ * size_t(d_.spec.agents[size_t(u)].action_dim()), 0.0f);
    own_.labels[size_t(u)].assign(own_cap_ * size_t(d_.spec.heads[size_t(u)].num_discrete), 0);
  }
  size_t maxo = 0, maxa = 0, maxh = 1;
  for (int u = 0; u < N; ++u) {
    AdamConfig ac;
    ac.lr = lr;
    ac.clip = ClipMode::GlobalNorm;
    ac.clip_norm = 1.0f;
    opts_.emplace_back(m.nets(u).actor->num_params(), ac);
    maxo = std::max(maxo, size_t(d_.spec.agents[size_t(u)].obs_dim));
    maxa = std::max(maxa, size_t(d_.spec.agents[size_t(u)].action_dim()));
    maxh = std::max(maxh, size_t(d_.spec.heads[size_t(u)].num_discrete));
  }
  const size_t B = size_t(batch_);
  xb_.assign(B * maxo, 0.0f);
  tb_.assign(B * maxa, 0.0f);
  yb_.assign(B * maxa, 0.0f);
  db_.assign(B * maxa, 0.0f);
  lb_.assign(B * maxh, 0);
  col_.assign(B, 0);
}

void BcRegulariser::add_own(int u, const float* obs, const float* action_vec) {
  if (own_cap_ == 0) return;
  const size_t U = size_t(u);
  const int O = own_.spec.agents[U].obs_dim, A = own_.spec.agents[U].action_dim();
  const HeadLayout& h = own_.spec.heads[U];
  const size_t i = own_next_[U];
  std::copy_n(obs, O, own_.obs[U].data() + i * size_t(O));
  std::copy_n(action_vec, A, own_.target[U].data() + i * size_t(A));
  for (int k = 0; k < h.num_discrete; ++k)
    own_.labels[U][i * size_t(h.num_discrete) + size_t(k)] =
        argmax(action_vec + h.discrete[size_t(k)].offset, h.discrete[size_t(k)].size);
  own_next_[U] = (i + 1) % own_cap_;
  own_count_[U] = std::min(own_cap_, own_count_[U] + 1);
  ++own_added_;
}

double BcRegulariser::step(Maddpg& m) {
  const int N = int(d_.spec.agents.size());
  double loss = 0;
  int n = 0;
  for (int u = 0; u < N; ++u) {
    const size_t S = d_.samples(u), SO = own_count_[size_t(u)];
    if (S == 0 && SO == 0) continue;
    const HeadLayout& h = d_.spec.heads[size_t(u)];
    const int O = d_.spec.agents[size_t(u)].obs_dim, A = d_.spec.agents[size_t(u)].action_dim();
    const int K = h.num_discrete;
    const int b = batch_;
    for (int r = 0; r < b; ++r) {
      // Own successful steps with probability own_share (always when there are no teacher labels).
      const bool own = SO > 0 && (S == 0 || rng_.uniform() < own_share_);
      const Demonstrations& src = own ? own_ : d_;
      const size_t s = rng_.below(uint32_t(own ? SO : S));
      std::copy_n(src.obs[size_t(u)].data() + s * size_t(O), O, xb_.data() + size_t(r) * O);
      std::copy_n(src.target[size_t(u)].data() + s * size_t(A), A, tb_.data() + size_t(r) * A);
      std::copy_n(src.labels[size_t(u)].data() + s * size_t(K), K, lb_.data() + size_t(r) * K);
    }
    Network& net = *m.nets(u).actor;
    loss += bc_loss_gradient(net, h, A, xb_.data(), tb_.data(), lb_.data(), b, yb_.data(), db_.data(), col_.data());
    opts_[size_t(u)].step(net.params(), net.grads());
    ++n;
  }
  return n ? loss / n : 0.0;
}

BcReport behaviour_clone(Maddpg& m, const Demonstrations& d, const BcOptions& opt) {
  const int N = int(d.spec.agents.size());
  if (N != m.num_agents()) throw std::invalid_argument("behaviour_clone: demonstrations and networks differ");
  BcReport rep;
  imitation_scores(m, d, &rep.accuracy_before, &rep.mse_before);
  const int B = std::min(opt.batch, m.config().max_batch);
  sim::Rng rng(sim::mix_seed(opt.seed, 0xbc));
  // The networks trained: one per unit (paper), or one per unit type on the
  // samples of all its units (entity networks share one actor per type; the
  // clone is copied to the type's other units at the end).
  const std::vector<std::vector<int>>& groups = m.network_groups();
  // Per network: its own optimiser, and its samples as (unit, sample) pairs.
  std::vector<Adam> opts;
  std::vector<std::vector<std::pair<int, uint32_t>>> order(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    AdamConfig ac;
    ac.lr = opt.lr;
    ac.clip = ClipMode::GlobalNorm;
    ac.clip_norm = 1.0f;
    opts.emplace_back(m.nets(groups[g].front()).actor->num_params(), ac);
    for (int u : groups[g])
      for (size_t k = 0; k < d.samples(u); ++k) order[g].emplace_back(u, uint32_t(k));
  }
  size_t maxo = 0, maxa = 0, maxh = 0;
  for (const auto& a : d.spec.agents) {
    maxo = std::max(maxo, size_t(a.obs_dim));
    maxa = std::max(maxa, size_t(a.action_dim()));
  }
  for (const auto& h : d.spec.heads) maxh = std::max(maxh, size_t(h.num_discrete));
  std::vector<float> xb(static_cast<size_t>(B) * maxo), tb(size_t(B) * maxa), yb(size_t(B) * maxa), db(size_t(B) * maxa);
  std::vector<int> lb(static_cast<size_t>(B) * std::max<size_t>(maxh, 1)), col(static_cast<size_t>(B));
  for (int ep = 0; ep < opt.epochs; ++ep) {
    double loss_sum = 0;
    int64_t nb = 0;
    for (size_t g = 0; g < groups.size(); ++g) {
      const int net_u = groups[g].front();  // the units of a group share sizes and heads
      const AgentSpec& sp = d.spec.agents[size_t(net_u)];
      const HeadLayout& h = d.spec.heads[size_t(net_u)];
      const int O = sp.obs_dim, A = sp.action_dim();
      auto& ord = order[g];
      // Fisher-Yates with the BC rng: deterministic shuffles.
      for (size_t i = ord.size(); i > 1; --i) std::swap(ord[i - 1], ord[rng.below(uint32_t(i))]);
      Network& net = *m.nets(net_u).actor;
      for (size_t s0 = 0; s0 + 1 <= ord.size(); s0 += size_t(B)) {
        const int b = int(std::min(size_t(B), ord.size() - s0));
        for (int r = 0; r < b; ++r) {
          const auto [u, s] = ord[s0 + size_t(r)];
          std::copy_n(d.obs[size_t(u)].data() + size_t(s) * size_t(O), O, xb.data() + size_t(r) * O);
          std::copy_n(d.target[size_t(u)].data() + size_t(s) * size_t(A), A, tb.data() + size_t(r) * A);
          for (int k = 0; k < h.num_discrete; ++k)
            lb[size_t(r) * size_t(h.num_discrete) + size_t(k)] =
                d.labels[size_t(u)][size_t(s) * size_t(h.num_discrete) + size_t(k)];
        }
        double l = bc_loss_gradient(net, h, A, xb.data(), tb.data(), lb.data(), b, yb.data(), db.data(), col.data());
        opts[g].step(net.params(), net.grads());
        loss_sum += l;
        ++nb;
      }
    }
    rep.epoch_loss.push_back(nb ? loss_sum / double(nb) : 0.0);
  }
  for (const auto& g : groups) {
    m.nets(g.front()).target_actor->copy_params_from(*m.nets(g.front()).actor);
    if (m.entity()) m.share_from(g.front());
  }
  imitation_scores(m, d, &rep.accuracy_after, &rep.mse_after, rep.head_accuracy);
  return rep;
}

}  // namespace skyisle::rl
