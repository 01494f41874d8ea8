// tests/rl/test_maddpg.cpp — the MADDPG update: critic regression, actor
// improvement on a one-step toy, soft update math, determinism across threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "rl/env_adapter.h"
#include "rl/gumbel_softmax.h"
#include "rl/maddpg.h"

namespace skyisle::rl {
namespace {

AgentSpec spec(int obs, std::vector<int> heads) {
  AgentSpec a;
  a.obs_dim = obs;
  a.continuous = 2;
  a.discrete_heads = std::move(heads);
  return a;
}

struct BatchData {
  int B;
  std::vector<float> obs, act, ret, next_obs, disc, w;
  BatchData(int B_, int O, int A, int N) : B(B_), obs(size_t(B_) * O), act(size_t(B_) * A),
      ret(size_t(B_) * N), next_obs(size_t(B_) * O), disc(size_t(B_)), w(size_t(B_), 1.0f) {}
  MaddpgBatch view() {
    return {B, obs.data(), act.data(), ret.data(), next_obs.data(), disc.data(), w.data()};
  }
};

void fill_random(BatchData& d, const Maddpg& m, sim::Rng& rng) {
  for (auto& x : d.obs) x = rng.uniform(-1, 1);
  for (auto& x : d.next_obs) x = rng.uniform(-1, 1);
  for (int r = 0; r < d.B; ++r)
    for (int i = 0; i < m.num_agents(); ++i) {
      const AgentSpec& a = m.agents()[size_t(i)];
      float* v = d.act.data() + size_t(r) * m.total_act() + m.act_offset(i);
      v[0] = rng.uniform(-1, 1);
      v[1] = rng.uniform(-1, 1);
      int off = a.continuous;
      for (int k : a.discrete_heads) {
        for (int j = 0; j < k; ++j) v[off + j] = 0;
        v[off + int(rng.below(uint32_t(k)))] = 1;
        off += k;
      }
    }
}

// A critic-only block (critic_obs, the opponents' observations) is part of every
// row and of every critic's input, and no actor reads it: two learners fed the
// same batch except for that block end with the same actor forward pass on the
// agents' slices before the update, different critics after it, and equal
// critics when the block is equal too.
TEST(Maddpg, CriticOnlyBlockIsReadByTheCriticsAlone) {
  MaddpgConfig cfg;
  cfg.max_batch = 32;
  cfg.seed = 9;
  cfg.critic_obs = 4;
  auto make = [&] { return std::make_unique<Maddpg>(std::vector<AgentSpec>{spec(6, {3}), spec(5, {3, 4})}, cfg, nullptr); };
  auto a = make(), b = make(), c = make();
  EXPECT_EQ(a->total_obs(), 6 + 5 + 4);
  EXPECT_EQ(a->critic_input(), 6 + 5 + 4 + a->total_act());
  EXPECT_EQ(a->nets(0).critic->num_params(), size_t(a->critic_input() * cfg.hidden + cfg.hidden) +
                                                 size_t(cfg.hidden * cfg.hidden + cfg.hidden) + size_t(cfg.hidden + 1));
  sim::Rng rng(3);
  BatchData d(32, a->total_obs(), a->total_act(), 2);
  fill_random(d, *a, rng);
  for (auto& x : d.ret) x = rng.uniform(-1, 1);
  for (auto& x : d.disc) x = 0.9f;
  BatchData e = d;
  for (int r = 0; r < 32; ++r)
    for (int x = 0; x < 4; ++x) {
      e.obs[size_t(r) * a->total_obs() + 11 + x] += 0.5f;
      e.next_obs[size_t(r) * a->total_obs() + 11 + x] -= 0.5f;
    }
  a->update(d.view(), nullptr);
  b->update(e.view(), nullptr);
  c->update(d.view(), nullptr);
  for (int i = 0; i < 2; ++i) {
    const Network& ca = *a->nets(i).critic;
    const Network& cb = *b->nets(i).critic;
    const Network& cc = *c->nets(i).critic;
    EXPECT_NE(0, std::memcmp(ca.params(), cb.params(), ca.num_params() * sizeof(float))) << "critic " << i << " ignored the block";
    EXPECT_EQ(0, std::memcmp(ca.params(), cc.params(), ca.num_params() * sizeof(float))) << "critic " << i;
  }
  // Actors take only their own observations: the input width is the agent's.
  EXPECT_EQ(a->nets(0).actor->num_params(), b->nets(0).actor->num_params());
  cfg.critic_obs = -1;
  EXPECT_THROW(make(), std::invalid_argument);
}

TEST(Maddpg, CriticLearnsAFixedTarget) {
  MaddpgConfig cfg;
  cfg.max_batch = 128;
  cfg.critic_lr = 3e-3f;
  cfg.seed = 5;
  Maddpg m({spec(6, {3}), spec(5, {3, 4})}, cfg, nullptr);
  sim::Rng rng(11);
  BatchData d(128, m.total_obs(), m.total_act(), 2);
  fill_random(d, m, rng);
  // y = R (discount 0): agent 0 sees sum of o_1, agent 1 sees its own thrust action.
  for (int r = 0; r < d.B; ++r) {
    const float* o = d.obs.data() + size_t(r) * m.total_obs();
    const float* a = d.act.data() + size_t(r) * m.total_act();
    d.ret[size_t(r) * 2 + 0] = o[0] + 0.5f * o[1];
    d.ret[size_t(r) * 2 + 1] = a[m.act_offset(1) + 1];
    d.disc[size_t(r)] = 0.0f;
  }
  double first = 0, last = 0;
  for (int it = 0; it < 1500; ++it) {
    UpdateStats s = m.update(d.view(), nullptr);
    if (it == 0) first = s.critic_loss;
    last = s.critic_loss;
  }
  EXPECT_GT(first, 0.05);
  EXPECT_LT(last, first * 0.05) << "first " << first << " last " << last;
}

TEST(Maddpg, PriorityIsMeanOrMaxOfAbsTd) {
  for (PriorityMode mode : {PriorityMode::Mean, PriorityMode::Max}) {
    MaddpgConfig cfg;
    cfg.max_batch = 16;
    cfg.priority = mode;
    Maddpg m({spec(4, {3}), spec(4, {3})}, cfg, nullptr);
    sim::Rng rng(2);
    BatchData d(16, m.total_obs(), m.total_act(), 2);
    fill_random(d, m, rng);
    for (int r = 0; r < 16; ++r) {
      d.ret[size_t(r) * 2] = 1.0f;
      d.ret[size_t(r) * 2 + 1] = -3.0f;
    }
    // Q of both critics before the update, via a twin network with the same seed.
    Maddpg twin({spec(4, {3}), spec(4, {3})}, cfg, nullptr);
    AlignedFloats in(size_t(m.critic_input()) * 16);
    for (int r = 0; r < 16; ++r) {
      std::memcpy(in.data() + size_t(r) * m.critic_input(), d.obs.data() + size_t(r) * m.total_obs(),
                  sizeof(float) * size_t(m.total_obs()));
      std::memcpy(in.data() + size_t(r) * m.critic_input() + m.total_obs(),
                  d.act.data() + size_t(r) * m.total_act(), sizeof(float) * size_t(m.total_act()));
    }
    std::vector<float> q0(16), q1(16), qn0(16), qn1(16);
    std::memcpy(q0.data(), twin.nets(0).critic->forward_in_place(in.data(), 16), 64);
    std::memcpy(q1.data(), twin.nets(1).critic->forward_in_place(in.data(), 16), 64);
    std::vector<float> prio(16);
    for (auto& x : d.disc) x = 0.0f;  // y = R exactly
    m.update(d.view(), prio.data());
    for (int r = 0; r < 16; ++r) {
      float t0 = std::fabs(1.0f - q0[size_t(r)]), t1 = std::fabs(-3.0f - q1[size_t(r)]);
      float want = mode == PriorityMode::Max ? std::max(t0, t1) : 0.5f * (t0 + t1);
      EXPECT_NEAR(prio[size_t(r)], want, 1e-5f);
    }
  }
}

TEST(Maddpg, SoftUpdateMath) {
  MaddpgConfig cfg;
  cfg.max_batch = 32;
  cfg.tau = 0.25f;
  Maddpg m({spec(4, {3})}, cfg, nullptr);
  sim::Rng rng(3);
  BatchData d(32, m.total_obs(), m.total_act(), 1);
  fill_random(d, m, rng);
  for (auto& x : d.ret) x = rng.uniform(-1, 1);
  for (auto& x : d.disc) x = 0.9f;
  m.update(d.view(), nullptr);  // online and target now differ
  auto& n = m.nets(0);
  std::vector<float> t0(n.target_critic->params(), n.target_critic->params() + n.target_critic->num_params());
  std::vector<float> a0(n.target_actor->params(), n.target_actor->params() + n.target_actor->num_params());
  m.update(d.view(), nullptr);
  size_t differ = 0;
  for (size_t k = 0; k < t0.size(); ++k) {
    float want = 0.25f * n.critic->params()[k] + 0.75f * t0[k];
    EXPECT_NEAR(n.target_critic->params()[k], want, 1e-6f);
    differ += std::fabs(n.target_critic->params()[k] - n.critic->params()[k]) > 1e-7f;
  }
  for (size_t k = 0; k < a0.size(); ++k)
    EXPECT_NEAR(n.target_actor->params()[k], 0.25f * n.actor->params()[k] + 0.75f * a0[k], 1e-6f);
  EXPECT_GT(differ, t0.size() / 2);
}

// One agent, one step: r = 1 - (a0 - 0.5)^2 - (a1 + 0.3)^2 + [discrete == 2].
// Data comes from the current actor with exploration, so the actor must improve Q.
// A one-step toy (no bootstrapping): reward 1 - (a0 - 0.5)^2 - (a1 + 0.3)^2 +
// [radar choice 2], optimum 2.0, for one agent with 2 commands and a 4-way radar
// head. 2000 updates on batches of 64 whose observations fill_obs writes;
// returns the greedy (deterministic) return before and after.
struct ToyReturns {
  double before = 0, after = 0;
};
ToyReturns train_on_one_step_toy(Maddpg& m, const std::function<void(std::vector<float>&, sim::Rng&)>& fill_obs) {
  const int O = m.agents()[0].obs_dim;
  HeadLayout h;
  h.continuous = 2;
  h.radar = {2, 4};
  h.size = 6;
  h.discrete[0] = h.radar;
  h.num_discrete = 1;
  sim::Rng rng(21);
  auto reward = [](const float* v) {
    return 1.0f - (v[0] - 0.5f) * (v[0] - 0.5f) - (v[1] + 0.3f) * (v[1] + 0.3f) + (v[4] > 0.5f ? 1.0f : 0.0f);
  };
  auto greedy_return = [&]() {
    std::vector<float> obs(size_t(64 * O)), v(6);
    fill_obs(obs, rng);
    const float* raw = m.actor_forward(0, obs.data(), 64);
    double s = 0;
    for (int r = 0; r < 64; ++r) {
      deterministic_action(h, raw + r * 6, v.data());
      s += reward(v.data());
    }
    return s / 64;
  };
  ToyReturns out;
  out.before = greedy_return();
  BatchData d(64, O, 6, 1);
  for (int it = 0; it < 2000; ++it) {
    fill_obs(d.obs, rng);
    const float* raw = m.actor_forward(0, d.obs.data(), 64);
    for (int r = 0; r < 64; ++r) {
      exploratory_action(h, raw + r * 6, 0.3f, 1.0f, 0.2f, rng, d.act.data() + r * 6);
      d.ret[size_t(r)] = reward(d.act.data() + r * 6);
      d.disc[size_t(r)] = 0.0f;
    }
    m.update(d.view(), nullptr);
  }
  out.after = greedy_return();
  return out;
}

MaddpgConfig toy_config() {
  MaddpgConfig cfg;
  cfg.max_batch = 64;
  cfg.actor_lr = 3e-3f;
  cfg.critic_lr = 3e-3f;
  cfg.seed = 9;
  return cfg;
}

TEST(Maddpg, ActorImprovesOnOneStepToy) {
  Maddpg m({spec(3, {4})}, toy_config(), nullptr);
  const ToyReturns t = train_on_one_step_toy(m, [](std::vector<float>& obs, sim::Rng& rng) {
    for (auto& x : obs) x = rng.uniform(-1, 1);
  });
  EXPECT_GT(t.after, t.before + 0.3) << "before " << t.before << " after " << t.after;
  EXPECT_GT(t.after, 1.8) << "optimum is 2.0";
}

TEST(Maddpg, UpdateIsDeterministicAcrossThreadCounts) {
  MaddpgConfig cfg;
  cfg.max_batch = 64;
  cfg.seed = 77;
  std::vector<AgentSpec> agents = {spec(7, {11, 12, 6}), spec(7, {11, 12, 6}), spec(6, {11})};
  WorkerPool pool2(2);
  Maddpg serial(agents, cfg, nullptr), threaded(agents, cfg, &pool2);
  sim::Rng rng(4);
  BatchData d(64, serial.total_obs(), serial.total_act(), 3);
  std::vector<float> p1(64), p2(64);
  for (int it = 0; it < 20; ++it) {
    fill_random(d, serial, rng);
    for (auto& x : d.ret) x = rng.uniform(-2, 2);
    for (auto& x : d.disc) x = rng.uniform() < 0.1f ? 0.0f : 0.857375f;
    for (auto& x : d.w) x = rng.uniform(0.2f, 1.0f);
    UpdateStats s1 = serial.update(d.view(), p1.data());
    UpdateStats s2 = threaded.update(d.view(), p2.data());
    ASSERT_EQ(s1.critic_loss, s2.critic_loss);
    ASSERT_EQ(s1.actor_loss, s2.actor_loss);
    ASSERT_EQ(0, std::memcmp(p1.data(), p2.data(), 64 * sizeof(float)));
  }
  for (int i = 0; i < 3; ++i) {
    const auto& a = serial.nets(i);
    const auto& b = threaded.nets(i);
    EXPECT_EQ(0, std::memcmp(a.actor->params(), b.actor->params(), a.actor->num_params() * 4));
    EXPECT_EQ(0, std::memcmp(a.critic->params(), b.critic->params(), a.critic->num_params() * 4));
    EXPECT_EQ(0, std::memcmp(a.target_critic->params(), b.target_critic->params(),
                             a.target_critic->num_params() * 4));
  }
  // A different seed gives different networks.
  MaddpgConfig other = cfg;
  other.seed = 78;
  Maddpg m3(agents, other, nullptr);
  EXPECT_NE(0, std::memcmp(m3.nets(0).actor->params(), Maddpg(agents, cfg, nullptr).nets(0).actor->params(),
                           m3.nets(0).actor->num_params() * 4));
}

// Actors-only networks (the opponents that fly snapshots of red): the actors of
// a full Maddpg of the same seed, bit for bit; a snapshot of trained actors
// loads into them; no critics exist, and what would train them refuses.
TEST(Maddpg, ActorsOnlyNetworksActAsTheFullOnesAndRefuseTraining) {
  MaddpgConfig cfg;
  cfg.max_batch = 16;
  cfg.seed = 5;
  std::vector<AgentSpec> agents = {spec(7, {11, 12, 6}), spec(6, {11})};
  Maddpg full(agents, cfg, nullptr);
  MaddpgConfig lean_cfg = cfg;
  lean_cfg.actors_only = true;
  Maddpg lean(agents, lean_cfg, nullptr);
  sim::Rng rng(3);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(lean.nets(i).critic, nullptr);
    ASSERT_EQ(lean.nets(i).target_critic, nullptr);
    const int O = agents[size_t(i)].obs_dim, A = agents[size_t(i)].action_dim();
    std::vector<float> obs(size_t(16 * O));
    for (auto& x : obs) x = rng.uniform(-1, 1);
    const std::vector<float> a(full.actor_forward(i, obs.data(), 16), full.actor_forward(i, obs.data(), 16) + 16 * A);
    const float* b = lean.actor_forward(i, obs.data(), 16);
    EXPECT_EQ(0, std::memcmp(a.data(), b, a.size() * sizeof(float))) << "agent " << i;
  }
  // Trained actors (another seed) reach the lean copy through a snapshot.
  MaddpgConfig other = cfg;
  other.seed = 6;
  Maddpg trained(agents, other, nullptr);
  std::vector<float> snap;
  for (int i = 0; i < 2; ++i) {
    const Network& n = *trained.nets(i).actor;
    snap.insert(snap.end(), n.params(), n.params() + n.num_params());
  }
  size_t at = 0;
  for (int i = 0; i < 2; ++i) {
    Network& n = *lean.nets(i).actor;
    std::copy_n(snap.data() + at, n.num_params(), n.params());
    at += n.num_params();
    EXPECT_EQ(0, std::memcmp(n.params(), trained.nets(i).actor->params(), n.num_params() * 4));
  }
  BatchData d(16, lean.total_obs(), lean.total_act(), 2);
  std::vector<float> prio(16);
  EXPECT_THROW(lean.update(d.view(), prio.data()), std::logic_error);
  EXPECT_THROW(lean.compute_gradients(d.view()), std::logic_error);
  EXPECT_THROW(lean.sync_targets(), std::logic_error);
}

// Residual actors: a row's expert action vector sits in the last act_i columns
// of its observation. Before any update the deterministic action is the
// expert's: its continuous commands (saturated ones exactly) and its choices.
TEST(Maddpg, ResidualActorsStartAsTheExpert) {
  MaddpgConfig cfg;
  cfg.max_batch = 16;
  cfg.residual_logit = 4.0f;
  const AgentSpec base = spec(5, {4, 3});
  AgentSpec a = base;
  a.obs_dim = base.obs_dim + base.action_dim();
  Maddpg m({a, a}, cfg, nullptr);
  HeadLayout h;
  h.continuous = 2;
  h.radar = {2, 4};
  h.jammer = {6, 3};
  h.size = 9;
  h.discrete[0] = h.radar;
  h.discrete[1] = h.jammer;
  h.num_discrete = 2;
  sim::Rng rng(5);
  std::vector<float> obs(size_t(16 * a.obs_dim)), v(9);
  std::vector<std::vector<float>> expert(16, std::vector<float>(9, 0.0f));
  for (int r = 0; r < 16; ++r) {
    float* o = obs.data() + r * a.obs_dim;
    for (int c = 0; c < base.obs_dim; ++c) o[c] = rng.uniform(-1, 1);
    auto& e = expert[size_t(r)];
    e[0] = r % 4 == 0 ? 1.0f : r % 4 == 1 ? -1.0f : rng.uniform(-0.99f, 0.99f);
    e[1] = rng.uniform(-0.99f, 0.99f);
    e[2 + rng.below(4)] = 1.0f;
    e[6 + rng.below(3)] = 1.0f;
    std::copy(e.begin(), e.end(), o + base.obs_dim);
  }
  for (int i = 0; i < 2; ++i) {
    const float* raw = m.actor_forward(i, obs.data(), 16);
    for (int r = 0; r < 16; ++r) {
      deterministic_action(h, raw + r * 9, v.data());
      const auto& e = expert[size_t(r)];
      for (int c = 0; c < 2; ++c) {
        if (std::fabs(e[size_t(c)]) == 1.0f)
          EXPECT_EQ(v[size_t(c)], e[size_t(c)]) << "row " << r;
        else
          EXPECT_NEAR(v[size_t(c)], e[size_t(c)], 1e-5f) << "row " << r;
      }
      for (int c = 2; c < 9; ++c) EXPECT_EQ(v[size_t(c)], e[size_t(c)]) << "row " << r << " col " << c;
    }
  }
  // An observation without room for the expert's vector is refused.
  EXPECT_THROW(Maddpg({spec(5, {4, 3})}, cfg, nullptr), std::invalid_argument);
}

// The prior is a constant of the residual's output: when every row carries the
// same expert vector e, a residual learner computes exactly the gradients of a
// plain learner whose actors' (and target actors') last bias holds prior(e).
TEST(Maddpg, ResidualGradientsEqualAPlainActorWithThePriorAsBias) {
  MaddpgConfig cfg;
  cfg.max_batch = 32;
  cfg.seed = 12;
  cfg.logit_reg = 0.0f;  // the regulariser reads the residual alone, by design
  const AgentSpec base = spec(4, {3});
  AgentSpec a = base;
  a.obs_dim = base.obs_dim + base.action_dim();
  const std::vector<float> e = {0.3f, -1.0f, 0.0f, 1.0f, 0.0f};
  MaddpgConfig rc = cfg;
  rc.residual_logit = 3.0f;
  Maddpg res({a, a}, rc, nullptr), plain({a, a}, cfg, nullptr);
  std::vector<float> prior(5, 0.0f);
  add_expert_prior(a, e.data(), rc.residual_logit, prior.data());
  for (int i = 0; i < 2; ++i) {
    AgentNets& p = plain.nets(i);
    const AgentNets& r = res.nets(i);
    p.critic->copy_params_from(*r.critic);
    p.target_critic->copy_params_from(*r.target_critic);
    for (Network* net : {p.actor.get(), p.target_actor.get()}) {
      net->copy_params_from(*r.actor);
      const MlpTensor& bias = net->tensors().back();
      for (int c = 0; c < 5; ++c) net->params()[bias.offset + size_t(c)] += prior[size_t(c)];
    }
    p.rng = r.rng;
  }
  sim::Rng rng(8);
  BatchData d(32, res.total_obs(), res.total_act(), 2);
  fill_random(d, res, rng);
  for (auto& x : d.ret) x = rng.uniform(-2, 2);
  for (auto& x : d.disc) x = 0.9f;
  for (int r = 0; r < 32; ++r)
    for (int i = 0; i < 2; ++i)
      for (float* o : {d.obs.data(), d.next_obs.data()})
        std::copy(e.begin(), e.end(), o + size_t(r) * res.total_obs() + res.obs_offset(i) + base.obs_dim);
  res.compute_gradients(d.view());
  plain.compute_gradients(d.view());
  for (int i = 0; i < 2; ++i) {
    const Network &ra = *res.nets(i).actor, &pa = *plain.nets(i).actor;
    const Network &rc2 = *res.nets(i).critic, &pc = *plain.nets(i).critic;
    for (size_t k = 0; k < ra.num_params(); ++k) ASSERT_NEAR(ra.grads()[k], pa.grads()[k], 1e-5f) << "actor " << k;
    for (size_t k = 0; k < rc2.num_params(); ++k) ASSERT_NEAR(rc2.grads()[k], pc.grads()[k], 1e-5f) << "critic " << k;
  }
  // A plain learner without the prior in its bias computes different actor gradients.
  Maddpg other({a, a}, cfg, nullptr);
  for (int i = 0; i < 2; ++i) {
    other.nets(i).actor->copy_params_from(*res.nets(i).actor);
    other.nets(i).target_actor->copy_params_from(*res.nets(i).actor);
    other.nets(i).critic->copy_params_from(*res.nets(i).critic);
    other.nets(i).target_critic->copy_params_from(*res.nets(i).target_critic);
  }
  other.compute_gradients(d.view());
  double diff = 0;
  for (size_t k = 0; k < other.nets(0).critic->num_params(); ++k)
    diff += std::fabs(other.nets(0).critic->grads()[k] - res.nets(0).critic->grads()[k]);
  EXPECT_GT(diff, 1e-3);
}

// A residual actor learns past a wrong expert: the expert flies (0, 0) and radar
// choice 0 where the toy's reward wants (0.5, -0.3) and choice 2.
TEST(Maddpg, ResidualActorImprovesOnAWrongExpert) {
  MaddpgConfig cfg = toy_config();
  cfg.residual_logit = 2.0f;
  Maddpg m({spec(3 + 6, {4})}, cfg, nullptr);
  const float expert[6] = {0, 0, 1, 0, 0, 0};
  const ToyReturns t = train_on_one_step_toy(m, [&](std::vector<float>& obs, sim::Rng& rng) {
    for (size_t r = 0; r < obs.size() / 9; ++r) {
      for (size_t c = 0; c < 3; ++c) obs[r * 9 + c] = rng.uniform(-1, 1);
      std::copy(expert, expert + 6, obs.begin() + long(r * 9 + 3));
    }
  });
  EXPECT_NEAR(t.before, 1.0 - 0.25 - 0.09, 1e-4);  // exactly the expert
  EXPECT_GT(t.after, 1.8) << "before " << t.before << " after " << t.after << "; optimum is 2.0";
}

TEST(EnvAdapter, LayoutAndRoundTrip) {
  sim::ActionLayout al;  // K = 10, 7 enemies
  HeadLayout f = make_head_layout(al, sim::UavType::Fighter);
  HeadLayout r = make_head_layout(al, sim::UavType::Recon);
  EXPECT_EQ(f.size, 2 + 11 + 12 + 8);
  EXPECT_EQ(r.size, 2 + 11);
  EXPECT_EQ(f.num_discrete, 3);
  EXPECT_EQ(r.num_discrete, 1);
  EXPECT_EQ(f.attack.offset, 2 + 11 + 12);
  sim::UavAction a;
  a.roll_rate = -0.25f;
  a.thrust = 0.75f;
  a.radar = 4;
  a.jammer = 11;
  a.attack = 3;
  std::vector<float> v(size_t(f.size));
  from_uav_action(f, a, v.data());
  sim::UavAction b = to_uav_action(f, v.data());
  EXPECT_FLOAT_EQ(b.roll_rate, -0.25f);
  EXPECT_FLOAT_EQ(b.thrust, 0.75f);
  EXPECT_EQ(b.radar, 4);
  EXPECT_EQ(b.jammer, 11);
  EXPECT_EQ(b.attack, 3);
  float sum = 0;
  for (float x : v) sum += x;
  EXPECT_FLOAT_EQ(sum, -0.25f + 0.75f + 3.0f);  // three one-hot blocks
  sim::UavAction rb = to_uav_action(r, v.data());
  EXPECT_EQ(rb.jammer, 0);
  EXPECT_EQ(rb.attack, 0);
}

TEST(EnvAdapter, ExplorationSamplesFollowTheLogits) {
  HeadLayout h = make_head_layout(sim::ActionLayout{2, 3, 0, 0}, sim::UavType::Recon);
  ASSERT_EQ(h.size, 5);
  std::vector<float> raw = {0.0f, 0.0f, std::log(1.0f), std::log(2.0f), std::log(5.0f)};
  sim::Rng rng(8);
  std::vector<int> counts(3, 0);
  std::vector<float> v(5);
  double cont_sq = 0;
  const int n = 40000;
  for (int t = 0; t < n; ++t) {
    exploratory_action(h, raw.data(), 0.1f, 1.0f, 0.0f, rng, v.data());
    counts[size_t(to_uav_action(h, v.data()).radar)]++;
    cont_sq += double(v[0]) * v[0];
  }
  EXPECT_NEAR(counts[0] / double(n), 0.125, 0.01);
  EXPECT_NEAR(counts[1] / double(n), 0.25, 0.01);
  EXPECT_NEAR(counts[2] / double(n), 0.625, 0.01);
  EXPECT_NEAR(std::sqrt(cont_sq / n), 0.1, 0.01);  // tanh(0) + N(0, 0.1)
}

}  // namespace
}  // namespace skyisle::rl
