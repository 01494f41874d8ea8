// Tests for rl/entity_net: the forward against an independent double-precision
// re-implementation of the header's math, finite-difference gradients (parameters
// and the critic's dQ/d(a_i)), parameters independent of the unit counts, slot
// permutation, error paths and no allocation after construction.
#include "rl/entity_net.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

long rl_test_malloc_calls();  // tests/rl/test_mlp.cpp: process-wide malloc counter

namespace skyisle::rl {
namespace {

constexpr int kFreqs = 2;  // K: radar K+1 choices, jammer K+2

HeadLayout heads_for(bool fighter, int enemies) {
  HeadLayout h;
  h.continuous = 2;
  int off = 2;
  h.radar = {off, kFreqs + 1};
  off += kFreqs + 1;
  if (fighter) {
    h.jammer = {off, kFreqs + 2};
    off += kFreqs + 2;
    h.attack = {off, enemies + 1};
    off += enemies + 1;
  }
  h.size = off;
  for (const HeadBlock* b : {&h.radar, &h.jammer, &h.attack})
    if (b->size > 0) h.discrete[size_t(h.num_discrete++)] = *b;
  return h;
}

// sim/world/observation.cpp: own 15 (recon 10), friends stride 4, enemies stride 11
// (recon observer 10), objective 6, contiguous in that order.
EntitySlots slots_for(bool fighter, int friends, int enemies) {
  EntitySlots s;
  s.own = 0;
  s.own_size = fighter ? 15 : 10;
  s.friends = s.own_size;
  s.friend_stride = 4;
  s.friend_count = friends;
  s.enemies = s.friends + 4 * friends;
  s.enemy_stride = fighter ? 11 : 10;
  s.enemy_count = enemies;
  s.objective = s.enemies + s.enemy_stride * enemies;
  s.objective_size = 6;
  s.size = s.objective + 6;
  return s;
}

EntityActorShape actor_shape(bool fighter, int friends, int enemies, int hidden = 8, int width = 6) {
  EntityActorShape a;
  a.obs = slots_for(fighter, friends, enemies);
  a.heads = heads_for(fighter, enemies);
  a.hidden = hidden;
  a.width = width;
  return a;
}

// One observation: random floats, friends in `dead` with alive = 0 (other floats
// left non-zero: only +0 is the mask), enemy slots in `empty` all zero, and
// enemy slot `passive_only` unseen (+0 = 0) but with a passive bearing (present).
void fill_obs(const EntitySlots& s, sim::Rng& rng, float* o, const std::vector<int>& dead,
              const std::vector<int>& empty, int passive_only = -1) {
  for (int i = 0; i < s.size; ++i) o[i] = rng.uniform(-1.0f, 1.0f);
  o[s.own] = 1.0f;
  for (int f = 0; f < s.friend_count; ++f) o[s.friends + f * s.friend_stride] = 1.0f;
  for (int f : dead) o[s.friends + f * s.friend_stride] = 0.0f;
  for (int e = 0; e < s.enemy_count; ++e) o[s.enemies + e * s.enemy_stride] = 1.0f;
  for (int e : empty) std::fill_n(o + s.enemies + e * s.enemy_stride, s.enemy_stride, 0.0f);
  if (passive_only >= 0) {
    float* x = o + s.enemies + passive_only * s.enemy_stride;
    std::fill_n(x, s.enemy_stride, 0.0f);
    x[s.enemy_stride - 3] = 1.0f;  // passive
    x[s.enemy_stride - 2] = 0.6f;  // cos / sin passive bearing
    x[s.enemy_stride - 1] = -0.8f;
  }
}

// Random non-zero biases: with zero biases an empty slot's encoder input sits
// exactly on the ReLU kink, which finite differences cannot resolve.
void randomize(Network& net, uint64_t seed) {
  sim::Rng rng(seed);
  net.init(rng);
  for (const MlpTensor& t : net.tensors())
    if (t.shape.size() == 1)
      for (size_t i = 0; i < t.size; ++i) net.params()[t.offset + i] = rng.uniform(-0.3f, 0.3f);
}

// ---------------------------------------------------------------------------
// Independent double-precision re-implementation of rl/entity_net.h's math.
using Vec = std::vector<double>;

struct Ref {
  const std::vector<MlpTensor>& ts;
  const Vec& p;
  const MlpTensor& find(const std::string& name) const {
    for (const MlpTensor& t : ts)
      if (t.name == name) return t;
    ADD_FAILURE() << "no tensor " << name;
    return ts.front();
  }
  Vec lin(const std::string& name, const Vec& x, bool relu) const {
    const MlpTensor& w = find(name + ".weight");
    const MlpTensor& b = find(name + ".bias");
    const int out = w.shape[0], in = w.shape[1];
    EXPECT_EQ(int(x.size()), in) << name;
    Vec y(static_cast<size_t>(out));
    for (int o = 0; o < out; ++o) {
      double s = p[b.offset + size_t(o)];
      for (int i = 0; i < in; ++i) s += p[w.offset + size_t(o) * size_t(in) + size_t(i)] * x[size_t(i)];
      y[size_t(o)] = relu ? std::max(0.0, s) : s;
    }
    return y;
  }
};

Vec slice(const double* x, int begin, int n) { return Vec(x + begin, x + begin + n); }
void append(Vec& a, const Vec& b) { a.insert(a.end(), b.begin(), b.end()); }
bool any_nonzero(const Vec& v) {
  return std::any_of(v.begin(), v.end(), [](double d) { return d != 0.0; });
}

// Masked mean pool helper: sum of the present encodings / max(1, count).
struct Pool {
  Vec sum;
  int n = 0;
  explicit Pool(int w) : sum(size_t(w), 0.0) {}
  void add(const Vec& u) {
    for (size_t i = 0; i < sum.size(); ++i) sum[i] += u[i];
    ++n;
  }
  Vec mean() const {
    Vec m = sum;
    for (double& v : m) v /= std::max(1, n);
    return m;
  }
};

Vec actor_ref(const EntityActorShape& sh, const Ref& r, const double* x) {
  const EntitySlots& o = sh.obs;
  const HeadLayout& hd = sh.heads;
  Vec s = slice(x, o.own, o.own_size);
  append(s, slice(x, o.objective, o.objective_size));
  Vec z0 = r.lin("self", s, true);
  Pool pf(sh.width), pe(sh.width);
  for (int f = 0; f < o.friend_count; ++f) {
    Vec xf = slice(x, o.friends + f * o.friend_stride, o.friend_stride);
    if (xf[0] != 0.0) pf.add(r.lin("friend", xf, true));
  }
  std::vector<Vec> v;
  for (int e = 0; e < o.enemy_count; ++e) {
    Vec xe = slice(x, o.enemies + e * o.enemy_stride, o.enemy_stride);
    v.push_back(r.lin("enemy", xe, true));
    if (any_nonzero(xe)) pe.add(v.back());
  }
  append(z0, pf.mean());
  append(z0, pe.mean());
  Vec z = r.lin("trunk1", r.lin("trunk0", z0, true), true);
  Vec fixed = r.lin("head", z, false);  // [continuous | radar | jammer | none]
  Vec out(size_t(hd.size), 0.0);
  size_t k = 0;
  for (int c = 0; c < hd.continuous; ++c) out[size_t(c)] = fixed[k++];
  for (int i = 0; i < hd.radar.size; ++i) out[size_t(hd.radar.offset + i)] = fixed[k++];
  for (int i = 0; i < hd.jammer.size; ++i) out[size_t(hd.jammer.offset + i)] = fixed[k++];
  if (hd.attack.size > 0) {
    out[size_t(hd.attack.offset)] = fixed[k++];
    Vec g = r.lin("query", z, false);
    for (int e = 0; e < o.enemy_count; ++e) {
      Vec a(g.size());
      for (size_t i = 0; i < g.size(); ++i) a[i] = std::max(0.0, v[size_t(e)][i] + g[i]);
      out[size_t(hd.attack.offset + 1 + e)] = r.lin("pointer", a, false)[0];
    }
  }
  EXPECT_EQ(k, fixed.size());
  return out;
}

double critic_ref(const EntityCriticShape& sh, const Ref& r, const double* row) {
  const EntitySlots& o = sh.obs;
  const HeadLayout& hd = sh.heads;
  const double* oi = row + sh.obs_offset;
  const double* ai = row + sh.act_offset;
  Vec s = slice(oi, o.own, o.own_size);
  append(s, slice(oi, o.objective, o.objective_size));
  append(s, slice(ai, 0, hd.continuous));
  append(s, slice(ai, hd.radar.offset, hd.radar.size));
  append(s, slice(ai, hd.jammer.offset, hd.jammer.size));
  if (hd.attack.size > 0) s.push_back(ai[hd.attack.offset]);
  Vec z0 = r.lin("self", s, true);
  Pool pa(sh.width), pe(sh.width);
  for (const EntityAlly& al : sh.allies) {
    const double* oj = row + al.obs_offset;
    const double* aj = row + al.act_offset;
    Vec y = slice(oj, 0, al.own_size);
    y.resize(size_t(sh.ally_own), 0.0);
    y.push_back(al.recon ? 1.0 : 0.0);
    append(y, slice(aj, 0, al.heads.continuous));
    append(y, slice(aj, al.heads.radar.offset, sh.radar_choices));
    if (al.heads.jammer.size > 0)
      append(y, slice(aj, al.heads.jammer.offset, sh.jammer_choices));
    else
      y.resize(y.size() + size_t(sh.jammer_choices), 0.0);
    y.push_back(al.heads.attack.size > 0 ? 1.0 - aj[al.heads.attack.offset] : 0.0);
    if (oj[0] != 0.0) pa.add(r.lin("ally", y, true));
  }
  Vec t(size_t(sh.width), 0.0);
  for (int e = 0; e < o.enemy_count; ++e) {
    Vec xe = slice(oi, o.enemies + e * o.enemy_stride, o.enemy_stride);
    Vec v = r.lin("enemy", xe, true);
    if (any_nonzero(xe)) pe.add(v);
    if (hd.attack.size > 0)
      for (size_t i = 0; i < t.size(); ++i) t[i] += ai[hd.attack.offset + 1 + e] * v[i];
  }
  append(z0, pa.mean());
  append(z0, pe.mean());
  append(z0, t);
  return r.lin("out", r.lin("trunk1", r.lin("trunk0", z0, true), true), false)[0];
}

// ---------------------------------------------------------------------------
// Finite differences on the double reference vs the float analytic gradients.
// loss(p) = sum_b,o c[b,o] * ref_out(p)[b,o].

template <typename RefLoss>
void check_param_grads(Network& net, const float* x, int B, const std::vector<float>& c, RefLoss ref_loss) {
  Vec p(net.params(), net.params() + net.num_params());
  net.zero_grad();
  net.forward(x, B);
  EXPECT_EQ(net.backward(c.data(), B, true, false), nullptr);
  const double h = 1e-6;
  for (const MlpTensor& t : net.tensors()) {
    double largest = 0.0;
    for (size_t i = 0; i < t.size; ++i) {
      const size_t k = t.offset + i;
      const double keep = p[k];
      p[k] = keep + h;
      const double lp = ref_loss(p);
      p[k] = keep - h;
      const double lm = ref_loss(p);
      p[k] = keep;
      const double fd = (lp - lm) / (2 * h);
      ASSERT_NEAR(net.grads()[k], fd, 1e-4 + 1e-3 * std::fabs(fd)) << t.name << "[" << i << "]";
      largest = std::max(largest, std::fabs(fd));
    }
    EXPECT_GT(largest, 1e-6) << t.name << " gets no gradient: the test does not exercise it";
  }
}

struct ActorCase {
  EntityActorShape shape;
  EntityActor net;
  int B = 3;
  std::vector<float> x, c;
  ActorCase(bool fighter, uint64_t seed)
      : shape(actor_shape(fighter, 3, 4)), net(shape, 4) {
    randomize(net, seed);
    sim::Rng rng(seed + 100);
    x.resize(size_t(B) * shape.obs.size);
    // Row 0: friend 1 dead, enemy 2 empty, enemy 3 passive-only; row 1: no friend
    // alive and no enemy present (both pools zero); row 2: everything present.
    fill_obs(shape.obs, rng, x.data(), {1}, {2}, 3);
    fill_obs(shape.obs, rng, x.data() + shape.obs.size, {0, 1, 2}, {0, 1, 2, 3});
    fill_obs(shape.obs, rng, x.data() + 2 * shape.obs.size, {}, {});
    c.resize(size_t(B) * shape.heads.size);
    for (float& v : c) v = rng.uniform(-1.0f, 1.0f);
  }
  double ref_loss(const Vec& p) const {
    Ref r{net.tensors(), p};
    double l = 0.0;
    for (int b = 0; b < B; ++b) {
      Vec xd(x.begin() + b * shape.obs.size, x.begin() + (b + 1) * shape.obs.size);
      Vec y = actor_ref(shape, r, xd.data());
      for (int o = 0; o < shape.heads.size; ++o) l += double(c[size_t(b * shape.heads.size + o)]) * y[size_t(o)];
    }
    return l;
  }
};

TEST(EntityActor, TensorNamesAndShapes) {
  EntityActor fighter(actor_shape(true, 3, 4, 64, 32), 2);
  const std::vector<std::pair<std::string, std::vector<int>>> want = {
      {"self.weight", {64, 21}},   {"self.bias", {64}},    {"friend.weight", {32, 4}},  {"friend.bias", {32}},
      {"enemy.weight", {32, 11}},  {"enemy.bias", {32}},   {"trunk0.weight", {64, 128}}, {"trunk0.bias", {64}},
      {"trunk1.weight", {64, 64}}, {"trunk1.bias", {64}},  {"head.weight", {10, 64}},   {"head.bias", {10}},
      {"query.weight", {32, 64}},  {"query.bias", {32}},   {"pointer.weight", {1, 32}}, {"pointer.bias", {1}}};
  ASSERT_EQ(fighter.tensors().size(), want.size());
  size_t off = 0;
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(fighter.tensors()[k].name, want[k].first);
    EXPECT_EQ(fighter.tensors()[k].shape, want[k].second) << want[k].first;
    EXPECT_EQ(fighter.tensors()[k].offset, off) << want[k].first;
    off += fighter.tensors()[k].size;
  }
  EXPECT_EQ(fighter.num_params(), off);
  EXPECT_EQ(fighter.in(), slots_for(true, 3, 4).size);
  EXPECT_EQ(fighter.out(), heads_for(true, 4).size);
  // Recon: [continuous | radar] head, no query or pointer.
  EntityActor recon(actor_shape(false, 3, 4, 64, 32), 2);
  ASSERT_EQ(recon.tensors().size(), 12u);
  EXPECT_EQ(recon.tensors()[0].shape, (std::vector<int>{64, 16}));
  EXPECT_EQ(recon.tensors()[4].shape, (std::vector<int>{32, 10}));
  EXPECT_EQ(recon.tensors()[10].name, "head.weight");
  EXPECT_EQ(recon.tensors()[10].shape, (std::vector<int>{5, 64}));
}

TEST(EntityActor, InitIsGlorotWithZeroBiases) {
  EntityActor net(actor_shape(true, 3, 4, 64, 32), 1);
  sim::Rng rng(5);
  net.init(rng);
  for (const MlpTensor& t : net.tensors()) {
    const float* p = net.params() + t.offset;
    if (t.shape.size() == 1) {
      for (size_t i = 0; i < t.size; ++i) ASSERT_EQ(p[i], 0.0f) << t.name;
      continue;
    }
    const float a = std::sqrt(6.0f / float(t.shape[0] + t.shape[1]));
    float largest = 0.0f;
    for (size_t i = 0; i < t.size; ++i) {
      ASSERT_LE(std::fabs(p[i]), a) << t.name;
      largest = std::max(largest, std::fabs(p[i]));
    }
    EXPECT_GT(largest, 0.5f * a) << t.name;
  }
}

TEST(EntityActor, ForwardMatchesReferenceMath) {
  for (bool fighter : {true, false}) {
    ActorCase f(fighter, fighter ? 11 : 12);
    const float* y = f.net.forward(f.x.data(), f.B);
    Vec p(f.net.params(), f.net.params() + f.net.num_params());
    Ref r{f.net.tensors(), p};
    for (int b = 0; b < f.B; ++b) {
      Vec xd(f.x.begin() + b * f.shape.obs.size, f.x.begin() + (b + 1) * f.shape.obs.size);
      Vec want = actor_ref(f.shape, r, xd.data());
      for (int o = 0; o < f.shape.heads.size; ++o)
        ASSERT_NEAR(y[b * f.shape.heads.size + o], want[size_t(o)], 1e-5) << "fighter " << fighter << " row " << b
                                                                          << " col " << o;
    }
  }
}

TEST(EntityActor, ParameterGradientsMatchFiniteDifferencesFighter) {
  ActorCase f(true, 21);
  check_param_grads(f.net, f.x.data(), f.B, f.c, [&](const Vec& p) { return f.ref_loss(p); });
}

TEST(EntityActor, ParameterGradientsMatchFiniteDifferencesRecon) {
  ActorCase f(false, 22);
  check_param_grads(f.net, f.x.data(), f.B, f.c, [&](const Vec& p) { return f.ref_loss(p); });
}

TEST(EntityActor, BackwardAccumulatesAndFalseLeavesGrads) {
  ActorCase f(true, 23);
  f.net.zero_grad();
  f.net.forward(f.x.data(), f.B);
  f.net.backward(f.c.data(), f.B, true, false);
  std::vector<float> once(f.net.grads(), f.net.grads() + f.net.num_params());
  f.net.backward(f.c.data(), f.B, true, false);
  for (size_t i = 0; i < once.size(); ++i) ASSERT_NEAR(f.net.grads()[i], 2.0f * once[i], 1e-6f) << i;
  f.net.backward(f.c.data(), f.B, false, false);
  for (size_t i = 0; i < once.size(); ++i) ASSERT_NEAR(f.net.grads()[i], 2.0f * once[i], 1e-6f) << i;
}

// forward copies what it needs: the caller may overwrite x before backward, and
// the results are bit-identical whatever the address of x (and on a repeat).
TEST(EntityActor, ForwardCopiesInputAndIsDeterministic) {
  ActorCase f(true, 24);
  const int n = f.shape.heads.size * f.B;
  const float* y = f.net.forward(f.x.data(), f.B);
  std::vector<float> y1(y, y + n);
  f.net.zero_grad();
  f.net.backward(f.c.data(), f.B, true, false);
  std::vector<float> g1(f.net.grads(), f.net.grads() + f.net.num_params());

  std::vector<float> shifted(f.x.size() + 3);
  std::copy(f.x.begin(), f.x.end(), shifted.begin() + 3);  // a differently aligned copy
  const float* y2 = f.net.forward_in_place(shifted.data() + 3, f.B);
  for (int i = 0; i < n; ++i) ASSERT_EQ(y1[size_t(i)], y2[i]) << i;
  std::fill(shifted.begin(), shifted.end(), 7.0f);  // scribble before backward
  f.net.zero_grad();
  f.net.backward(f.c.data(), f.B, true, false);
  for (size_t i = 0; i < g1.size(); ++i) ASSERT_EQ(g1[i], f.net.grads()[i]) << i;
}

// The same tensors fly a unit at 5 v 5 and 50 v 50; empty extra slots change nothing.
TEST(EntityActor, ParametersDoNotDependOnUnitCounts) {
  for (bool fighter : {true, false}) {
    const EntityActorShape s5 = actor_shape(fighter, 4, 5, 64, 32), s50 = actor_shape(fighter, 49, 50, 64, 32);
    EntityActor a5(s5, 2), a50(s50, 2);
    ASSERT_TRUE(a5.same_tensors(a50));
    ASSERT_EQ(a5.num_params(), a50.num_params());
    for (size_t k = 0; k < a5.tensors().size(); ++k) {
      EXPECT_EQ(a5.tensors()[k].name, a50.tensors()[k].name);
      EXPECT_EQ(a5.tensors()[k].shape, a50.tensors()[k].shape);
    }
    randomize(a5, 31);
    a50.copy_params_from(a5);
    for (size_t i = 0; i < a5.num_params(); ++i) ASSERT_EQ(a5.params()[i], a50.params()[i]);

    sim::Rng rng(32);
    const int B = 2;
    std::vector<float> x5(size_t(B) * s5.obs.size), x50(size_t(B) * s50.obs.size, 0.0f);
    for (int b = 0; b < B; ++b) {
      float* o5 = x5.data() + b * s5.obs.size;
      float* o50 = x50.data() + b * s50.obs.size;
      fill_obs(s5.obs, rng, o5, {b}, {4 - b});
      std::copy_n(o5, s5.obs.own_size, o50);
      std::copy_n(o5 + s5.obs.friends, 4 * 4, o50 + s50.obs.friends);
      std::copy_n(o5 + s5.obs.enemies, 5 * s5.obs.enemy_stride, o50 + s50.obs.enemies);
      std::copy_n(o5 + s5.obs.objective, 6, o50 + s50.obs.objective);
    }
    const float* p5 = a5.forward(x5.data(), B);
    std::vector<float> y5(p5, p5 + B * a5.out());
    const float* y50 = a50.forward(x50.data(), B);
    // Every 5 v 5 column: continuous, radar, jammer, none and the shared enemies' logits.
    for (int b = 0; b < B; ++b)
      for (int col = 0; col < a5.out(); ++col)
        ASSERT_NEAR(y5[size_t(b * a5.out() + col)], y50[b * a50.out() + col], 1e-5f)
            << "fighter " << fighter << " row " << b << " col " << col;
  }
}

// Swapping two enemy slots swaps their attack logits and changes nothing else.
TEST(EntityActor, EnemyPermutationSwapsAttackLogits) {
  const EntityActorShape s = actor_shape(true, 6, 7, 64, 32);
  EntityActor net(s, 1);
  randomize(net, 41);
  sim::Rng rng(42);
  std::vector<float> x(size_t(s.obs.size));
  fill_obs(s.obs, rng, x.data(), {2}, {5});
  const int a = s.heads.attack.offset;
  for (auto [i, j] : {std::pair{0, 3}, std::pair{1, 5}}) {
    const float* p0 = net.forward(x.data(), 1);
    std::vector<float> y0(p0, p0 + net.out());
    std::vector<float> xs = x;
    std::swap_ranges(xs.begin() + s.obs.enemies + i * 11, xs.begin() + s.obs.enemies + (i + 1) * 11,
                     xs.begin() + s.obs.enemies + j * 11);
    const float* y1 = net.forward(xs.data(), 1);
    for (int col = 0; col < net.out(); ++col) {
      int want = col;
      if (col == a + 1 + i) want = a + 1 + j;
      if (col == a + 1 + j) want = a + 1 + i;
      EXPECT_NEAR(y1[col], y0[size_t(want)], 1e-5f) << "swap " << i << "," << j << " col " << col;
    }
    // The swapped logits really differ (else the test would prove nothing).
    EXPECT_GT(std::fabs(y0[size_t(a + 1 + i)] - y0[size_t(a + 1 + j)]), 1e-4f);
  }
}

TEST(EntityActor, ErrorPaths) {
  ActorCase f(true, 51);
  EXPECT_THROW(f.net.backward(f.c.data(), 1, true, false), std::invalid_argument);  // no forward yet
  EXPECT_THROW(f.net.forward(f.x.data(), 0), std::invalid_argument);
  EXPECT_THROW(f.net.forward(f.x.data(), 5), std::invalid_argument);
  EXPECT_THROW(f.net.forward_in_place(f.x.data(), 5), std::invalid_argument);
  f.net.forward(f.x.data(), 2);
  EXPECT_THROW(f.net.backward(f.c.data(), 3, true, false), std::invalid_argument);
  EXPECT_THROW(f.net.backward(f.c.data(), 2, true, true), std::logic_error);
  EXPECT_THROW(f.net.backward(f.c.data(), 2), std::logic_error);  // default need_input_grad = true
  EXPECT_THROW(f.net.input_grad_range(f.c.data(), 2, 0, 2), std::invalid_argument);
  EXPECT_NO_THROW(f.net.backward(f.c.data(), 2, true, false));
}

TEST(EntityActor, BadShapesThrow) {
  auto throws = [](EntityActorShape s, int max_batch = 2) {
    EXPECT_THROW({ EntityActor net(s, max_batch); }, std::invalid_argument);
  };
  EXPECT_NO_THROW(EntityActor(actor_shape(true, 3, 4), 2));
  EXPECT_NO_THROW(EntityActor(actor_shape(true, 0, 0), 2));  // no friends, no enemies
  EntityActorShape s = actor_shape(true, 3, 4);
  s.obs.size += 1;
  throws(s);  // sizes do not add up
  s = actor_shape(true, 3, 4);
  s.obs.objective += 1;
  throws(s);  // objective block outside the observation
  s = actor_shape(true, 3, 4);
  s.obs.enemies -= 1;
  throws(s);  // enemies overlap friends
  s = actor_shape(true, 3, 4);
  s.heads = heads_for(true, 5);
  throws(s);  // attack head != enemy_count + 1
  s = actor_shape(true, 3, 4);
  s.heads.size += 1;
  throws(s);  // head blocks do not add up
  s = actor_shape(true, 3, 4);
  std::swap(s.heads.radar.offset, s.heads.jammer.offset);
  throws(s);  // blocks out of layout order
  s = actor_shape(true, 3, 4);
  s.hidden = 0;
  throws(s);
  s = actor_shape(true, 3, 4);
  s.width = -1;
  throws(s);
  s = actor_shape(true, 3, 4);
  throws(s, 0);  // max_batch
  s = actor_shape(true, 3, 4);
  s.obs.size -= 4 * 3;
  s.obs.enemies -= 4 * 3;
  s.obs.objective -= 4 * 3;
  s.obs.friend_count = 0;
  s.obs.friend_stride = 0;
  throws(s);  // the friend encoder's width must be known even without friends
}

// ---------------------------------------------------------------------------
// Critic fixture: agent i (fighter or recon) with 2 fighter allies and 1 recon
// ally, F = 3 friends and E = 4 enemies. Joint row
//   [o_i | o_f1 | o_f2 | o_r | x (critic-only, 5 floats) | a_i | a_f1 | a_f2 | a_r].

struct CriticCase {
  EntityCriticShape shape;
  int B = 3;
  std::vector<float> x, c;

  static EntityCriticShape make(bool agent_fighter, int F, int E, int hidden, int width) {
    const EntitySlots fo = slots_for(true, F, E), ro = slots_for(false, F, E);
    const HeadLayout fh = heads_for(true, E), rh = heads_for(false, E);
    EntityCriticShape s;
    s.obs = agent_fighter ? fo : ro;
    s.heads = agent_fighter ? fh : rh;
    int off = 0;
    s.obs_offset = off;
    off += s.obs.size;
    // F allies (the agent's friends), every third one a recon: fighter, fighter, recon, ...
    for (int j = 0; j < F; ++j) {
      const bool r = j % 3 == 2;
      EntityAlly al;
      al.recon = r;
      al.obs_offset = off;
      al.own_size = r ? 10 : 15;
      al.heads = r ? rh : fh;
      off += r ? ro.size : fo.size;
      s.allies.push_back(al);
    }
    off += 5;  // critic-only block x
    s.act_offset = off;
    off += s.heads.size;
    for (EntityAlly& al : s.allies) {
      al.act_offset = off;
      off += al.heads.size;
    }
    s.row = off;
    s.ally_own = 15;
    s.radar_choices = kFreqs + 1;
    s.jammer_choices = kFreqs + 2;
    s.hidden = hidden;
    s.width = width;
    return s;
  }

  CriticCase(bool agent_fighter, uint64_t seed) : shape(make(agent_fighter, 3, 4, 8, 6)) {
    sim::Rng rng(seed);
    x.resize(size_t(B) * shape.row);
    for (int b = 0; b < B; ++b) {
      float* r = x.data() + size_t(b) * shape.row;
      for (int i = 0; i < shape.row; ++i) r[i] = rng.uniform(-1.0f, 1.0f);
      // Row 0: enemy 2 empty, enemy 3 passive-only; row 1: no enemy present;
      // row 2: all present. Ally 1 is dead in rows 0 and 1.
      const std::vector<int> empty = b == 0 ? std::vector<int>{2} : b == 1 ? std::vector<int>{0, 1, 2, 3}
                                                                       : std::vector<int>{};
      fill_obs(shape.obs, rng, r + shape.obs_offset, {1}, empty, b == 0 ? 3 : -1);
      for (size_t j = 0; j < shape.allies.size(); ++j) r[shape.allies[j].obs_offset] = (j == 1 && b < 2) ? 0.0f : 1.0f;
      // Soft actions (values in [0, 1]) so every attack entry weighs its v_e.
      for (int k = shape.heads.continuous; k < shape.heads.size; ++k)
        r[shape.act_offset + k] = rng.uniform(0.0f, 1.0f);
    }
    c.resize(size_t(B));
    for (float& v : c) v = rng.uniform(-1.0f, 1.0f);
  }
  double ref_loss(const Network& net, const Vec& p, const Vec& xd) const {
    Ref r{net.tensors(), p};
    double l = 0.0;
    for (int b = 0; b < B; ++b) l += double(c[size_t(b)]) * critic_ref(shape, r, xd.data() + size_t(b) * shape.row);
    return l;
  }
};

TEST(EntityCritic, TensorNamesAndShapes) {
  EntityCritic net(CriticCase::make(true, 3, 4, 64, 32), 2);
  // self: own 15 + objective 6 + a_fix (2 + 3 + 4 + 1); ally: 15 + 1 + 2 + 3 + 4 + 1.
  const std::vector<std::pair<std::string, std::vector<int>>> want = {
      {"self.weight", {64, 31}},    {"self.bias", {64}},   {"ally.weight", {32, 26}},  {"ally.bias", {32}},
      {"enemy.weight", {32, 11}},   {"enemy.bias", {32}},  {"trunk0.weight", {64, 160}}, {"trunk0.bias", {64}},
      {"trunk1.weight", {64, 64}},  {"trunk1.bias", {64}}, {"out.weight", {1, 64}},    {"out.bias", {1}}};
  ASSERT_EQ(net.tensors().size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(net.tensors()[k].name, want[k].first);
    EXPECT_EQ(net.tensors()[k].shape, want[k].second) << want[k].first;
  }
  EXPECT_EQ(net.out(), 1);
  // A recon agent's critic: the same list, only self (and the enemy stride) differ.
  EntityCritic recon(CriticCase::make(false, 3, 4, 64, 32), 2);
  ASSERT_EQ(recon.tensors().size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) EXPECT_EQ(recon.tensors()[k].name, want[k].first);
  EXPECT_EQ(recon.tensors()[0].shape, (std::vector<int>{64, 10 + 6 + 5}));
  EXPECT_EQ(recon.tensors()[2].shape, net.tensors()[2].shape);
  EXPECT_EQ(recon.tensors()[6].shape, net.tensors()[6].shape);
}

TEST(EntityCritic, ForwardMatchesReferenceMath) {
  for (bool fighter : {true, false}) {
    CriticCase f(fighter, fighter ? 61 : 62);
    EntityCritic net(f.shape, 4);
    randomize(net, 63);
    const float* q = net.forward_in_place(f.x.data(), f.B);
    Vec p(net.params(), net.params() + net.num_params());
    Ref r{net.tensors(), p};
    Vec xd(f.x.begin(), f.x.end());
    for (int b = 0; b < f.B; ++b)
      EXPECT_NEAR(q[b], critic_ref(f.shape, r, xd.data() + size_t(b) * f.shape.row), 1e-5) << fighter << " " << b;
  }
}

TEST(EntityCritic, ParameterGradientsMatchFiniteDifferences) {
  for (bool fighter : {true, false}) {
    SCOPED_TRACE(fighter ? "fighter agent" : "recon agent");
    CriticCase f(fighter, fighter ? 71 : 72);
    EntityCritic net(f.shape, 4);
    randomize(net, 73);
    Vec xd(f.x.begin(), f.x.end());
    check_param_grads(net, f.x.data(), f.B, f.c, [&](const Vec& p) { return f.ref_loss(net, p, xd); });
  }
}

// dQ/d(a_i) over agent i's action columns, attack entries included (through t).
TEST(EntityCritic, ActionGradientMatchesFiniteDifferences) {
  for (bool fighter : {true, false}) {
    SCOPED_TRACE(fighter ? "fighter agent" : "recon agent");
    CriticCase f(fighter, fighter ? 81 : 82);
    EntityCritic net(f.shape, 4);
    randomize(net, 83);
    net.zero_grad();
    for (size_t i = 0; i < net.num_params(); ++i) net.grads()[i] = float(i % 7) * 0.25f;
    std::vector<float> grads_before(net.grads(), net.grads() + net.num_params());
    net.forward(f.x.data(), f.B);
    const int count = f.shape.heads.size;
    const float* g = net.input_grad_range(f.c.data(), f.B, f.shape.act_offset, count);
    for (size_t i = 0; i < grads_before.size(); ++i) ASSERT_EQ(net.grads()[i], grads_before[i]) << "grads touched";
    Vec p(net.params(), net.params() + net.num_params());
    Vec xd(f.x.begin(), f.x.end());
    const double h = 1e-6;
    double largest_attack = 0.0;
    for (int b = 0; b < f.B; ++b)
      for (int k = 0; k < count; ++k) {
        double& v = xd[size_t(b) * f.shape.row + f.shape.act_offset + k];
        const double keep = v;
        v = keep + h;
        const double lp = f.ref_loss(net, p, xd);
        v = keep - h;
        const double lm = f.ref_loss(net, p, xd);
        v = keep;
        const double fd = (lp - lm) / (2 * h);
        ASSERT_NEAR(g[b * count + k], fd, 1e-4 + 1e-3 * std::fabs(fd)) << "row " << b << " action col " << k;
        if (fighter && k > f.shape.heads.attack.offset) largest_attack = std::max(largest_attack, std::fabs(fd));
      }
    if (fighter) {
      EXPECT_GT(largest_attack, 1e-4) << "attack entries get no gradient";
    }
  }
}

TEST(EntityCritic, BackwardAccumulatesIntoGrads) {
  CriticCase f(true, 91);
  EntityCritic net(f.shape, 4);
  randomize(net, 92);
  net.zero_grad();
  net.forward(f.x.data(), f.B);
  EXPECT_EQ(net.backward(f.c.data(), f.B, true, false), nullptr);
  std::vector<float> once(net.grads(), net.grads() + net.num_params());
  net.backward(f.c.data(), f.B, true, false);
  for (size_t i = 0; i < once.size(); ++i) ASSERT_NEAR(net.grads()[i], 2.0f * once[i], 1e-6f) << i;
  // input_grad_range between forward and backward does not disturb the backward.
  net.input_grad_range(f.c.data(), f.B, f.shape.act_offset, f.shape.heads.size);
  net.backward(f.c.data(), f.B, true, false);
  for (size_t i = 0; i < once.size(); ++i) ASSERT_NEAR(net.grads()[i], 3.0f * once[i], 1e-6f) << i;
}

// Dead extra allies, empty extra enemy slots and zero extra attack entries: a
// critic built for more units gives the same Q with the same tensors.
TEST(EntityCritic, ParametersDoNotDependOnUnitCounts) {
  // The same 3 allies plus 5 dead ones, and 9 enemy slots instead of 4.
  const EntityCriticShape small = CriticCase::make(true, 3, 4, 16, 8), bigger = CriticCase::make(true, 8, 9, 16, 8);
  EntityCritic c1(small, 2), c2(bigger, 2);
  ASSERT_TRUE(c1.same_tensors(c2));
  randomize(c1, 101);
  c2.copy_params_from(c1);

  CriticCase f(true, 102);
  const int B = 2;
  std::vector<float> x2(size_t(B) * bigger.row, 0.0f);
  sim::Rng rng(103);
  for (int b = 0; b < B; ++b) {
    const float* r1 = f.x.data() + size_t(b) * small.row;
    float* r2 = x2.data() + size_t(b) * bigger.row;
    for (int i = 0; i < bigger.row; ++i) r2[i] = rng.uniform(-1.0f, 1.0f);  // garbage in unread/dead parts
    // Agent i's observation: own, friends, first 4 enemies, objective; rest empty.
    const EntitySlots& s1 = small.obs;
    const EntitySlots& s2 = bigger.obs;
    std::copy_n(r1 + s1.own, s1.own_size, r2 + s2.own);
    std::copy_n(r1 + s1.enemies, 4 * 11, r2 + s2.enemies);
    std::fill_n(r2 + s2.enemies + 4 * 11, 5 * 11, 0.0f);
    std::copy_n(r1 + s1.objective, 6, r2 + s2.objective);
    // Actions: a_fix and the first 4 attack entries; the extra ones 0.
    std::copy_n(r1 + small.act_offset, small.heads.size, r2 + bigger.act_offset);
    std::fill_n(r2 + bigger.act_offset + small.heads.size, 5, 0.0f);
    for (size_t j = 0; j < small.allies.size(); ++j) {
      const EntityAlly &a1 = small.allies[j], &a2 = bigger.allies[j];
      std::copy_n(r1 + a1.obs_offset, a1.own_size, r2 + a2.obs_offset);
      std::copy_n(r1 + a1.act_offset, a1.heads.attack.size > 0 ? a1.heads.attack.offset + 1 : a1.heads.size,
                  r2 + a2.act_offset);
    }
    for (size_t j = small.allies.size(); j < bigger.allies.size(); ++j) r2[bigger.allies[j].obs_offset] = 0.0f;
  }
  const float* p1 = c1.forward(f.x.data(), B);
  std::vector<float> q1(p1, p1 + B);
  const float* q2 = c2.forward(x2.data(), B);
  for (int b = 0; b < B; ++b) EXPECT_NEAR(q1[size_t(b)], q2[b], 1e-5f) << b;
}

TEST(EntityCritic, ErrorPaths) {
  CriticCase f(true, 111);
  EntityCritic net(f.shape, 4);
  randomize(net, 112);
  const int a = f.shape.act_offset, n = f.shape.heads.size;
  EXPECT_THROW(net.input_grad_range(f.c.data(), 1, a, n), std::invalid_argument);  // no forward yet
  EXPECT_THROW(net.forward(f.x.data(), 0), std::invalid_argument);
  EXPECT_THROW(net.forward_in_place(f.x.data(), 5), std::invalid_argument);
  net.forward(f.x.data(), 2);
  EXPECT_THROW(net.backward(f.c.data(), 3, true, false), std::invalid_argument);
  EXPECT_THROW(net.backward(f.c.data(), 2, true, true), std::logic_error);
  EXPECT_THROW(net.backward(f.c.data(), 2, false, true), std::logic_error);
  EXPECT_THROW(net.input_grad_range(f.c.data(), 3, a, n), std::invalid_argument);
  EXPECT_THROW(net.input_grad_range(f.c.data(), 2, a + 1, n - 1), std::invalid_argument);
  EXPECT_THROW(net.input_grad_range(f.c.data(), 2, a, n - 1), std::invalid_argument);
  EXPECT_THROW(net.input_grad_range(f.c.data(), 2, 0, 4), std::invalid_argument);
  EXPECT_NO_THROW(net.input_grad_range(f.c.data(), 2, a, n));
  EXPECT_NO_THROW(net.backward(f.c.data(), 2, true, false));
}

// Target networks are forward-only: the same outputs with a smaller workspace,
// and no backward.
TEST(EntityNet, ForwardOnlyNetworksMatchAndRefuseBackward) {
  CriticCase f(true, 121);
  EntityCritic full(f.shape, 4), lean(f.shape, 4, true);
  randomize(full, 122);
  lean.copy_params_from(full);
  EXPECT_LT(lean.workspace_floats(), full.workspace_floats());
  const float q_full = full.forward(f.x.data(), 1)[0];
  EXPECT_EQ(lean.forward(f.x.data(), 1)[0], q_full);
  EXPECT_THROW(lean.backward(f.c.data(), 1, true, false), std::logic_error);
  EXPECT_THROW(lean.input_grad_range(f.c.data(), 1, f.shape.act_offset, f.shape.heads.size), std::logic_error);
  ActorCase g(true, 123);
  EntityActor actor_lean(g.net.shape(), g.net.max_batch(), true);
  actor_lean.copy_params_from(g.net);
  EXPECT_LT(actor_lean.workspace_floats(), g.net.workspace_floats());
  const float* a = g.net.forward(g.x.data(), 1);
  const std::vector<float> want(a, a + g.net.out());
  const float* b = actor_lean.forward(g.x.data(), 1);
  for (int k = 0; k < g.net.out(); ++k) EXPECT_EQ(b[k], want[size_t(k)]) << k;
  EXPECT_THROW(actor_lean.backward(g.c.data(), 1, true, false), std::logic_error);
}

TEST(EntityCritic, BadShapesThrow) {
  const EntityCriticShape good = CriticCase::make(true, 3, 4, 8, 6);
  auto throws = [](const EntityCriticShape& s, int max_batch = 2) {
    EXPECT_THROW({ EntityCritic net(s, max_batch); }, std::invalid_argument);
  };
  EXPECT_NO_THROW(EntityCritic(good, 2));
  EntityCriticShape s = good;
  s.allies.clear();
  EXPECT_NO_THROW(EntityCritic(s, 2));  // a lone unit: zero ally pool
  s = good;
  s.obs.size += 1;
  throws(s);
  s = good;
  s.obs_offset = s.row - s.obs.size + 1;
  throws(s);  // observation runs past the row
  s = good;
  s.act_offset = s.row - s.heads.size + 1;
  throws(s);  // action runs past the row
  s = good;
  s.act_offset = -1;
  throws(s);
  s = good;
  s.heads = heads_for(true, 3);
  throws(s);  // attack head != enemy_count + 1
  s = good;
  s.radar_choices += 1;
  throws(s);  // allies' radar heads no longer match
  s = good;
  s.jammer_choices += 1;
  throws(s);  // a fighter ally's jammer is neither 0 nor jammer_choices
  s = good;
  s.allies[2].heads = heads_for(true, 4);
  throws(s);  // a recon with jammer and attack heads
  s = good;
  s.allies[0].own_size = 16;
  throws(s);  // wider than ally_own
  s = good;
  s.allies[1].obs_offset = s.row - 2;
  throws(s);  // ally own block past the row
  s = good;
  s.allies[1].act_offset = s.row - 2;
  throws(s);  // ally action past the row
  s = good;
  s.allies[0].heads.continuous = 3;
  s.allies[0].heads.size += 1;
  s.allies[0].heads.radar.offset += 1;
  s.allies[0].heads.jammer.offset += 1;
  s.allies[0].heads.attack.offset += 1;
  throws(s);  // continuous width differs from the agent's
  s = good;
  s.hidden = 0;
  throws(s);
  s = good;
  s.width = 0;
  throws(s);
  s = good;
  s.ally_own = 0;
  throws(s);
  throws(good, 0);  // max_batch
}

// ---------------------------------------------------------------------------
// No allocation after construction, at the 50 v 50 shapes (hot paths: rollouts at
// batch 1, updates at batch 256).
TEST(EntityNet, ForwardBackwardDoNotAllocate) {
  const int B = 256;
  EntityActor actor(actor_shape(true, 49, 50, 64, 32), B);
  EntityActor recon(actor_shape(false, 49, 50, 64, 32), B);
  EntityCritic critic(CriticCase::make(true, 49, 50, 64, 32), B);
  randomize(actor, 1);
  randomize(recon, 2);
  randomize(critic, 3);
  sim::Rng rng(4);
  std::vector<float> xa(size_t(B) * actor.in()), xr(size_t(B) * recon.in()), xc(size_t(B) * critic.in());
  for (int b = 0; b < B; ++b) {
    fill_obs(actor.shape().obs, rng, xa.data() + size_t(b) * actor.in(), {1, 2}, {3, 4});
    fill_obs(recon.shape().obs, rng, xr.data() + size_t(b) * recon.in(), {1}, {5});
  }
  for (float& v : xc) v = rng.uniform(0.0f, 1.0f);
  std::vector<float> da(size_t(B) * actor.out(), 0.5f), dr(size_t(B) * recon.out(), 0.25f), dq(size_t(B), 1.0f);
  const int a = critic.shape().act_offset, n = critic.shape().heads.size;
  const long before = rl_test_malloc_calls();
  for (int batch : {1, 7, B}) {
    actor.forward(xa.data(), batch);
    actor.backward(da.data(), batch, true, false);
    actor.forward_in_place(xa.data(), batch);
    recon.forward(xr.data(), batch);
    recon.backward(dr.data(), batch, true, false);
    critic.forward_in_place(xc.data(), batch);
    critic.backward(dq.data(), batch, true, false);
    critic.input_grad_range(dq.data(), batch, a, n);
  }
  EXPECT_EQ(rl_test_malloc_calls() - before, 0);
}

}  // namespace
}  // namespace skyisle::rl
