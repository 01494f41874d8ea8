// Tests for rl/mlp: layout, init, finite-difference gradients (params, inputs).
#include "rl/mlp.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <vector>

// Counts every heap allocation of the process (glibc: operator new and Eigen's
// aligned_malloc both end in malloc), to prove forward/backward allocate nothing.
extern "C" void* __libc_malloc(size_t);
static std::atomic<long> g_malloc_calls{0};
extern "C" void* malloc(size_t n) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
// Shared with the other rl test files (declared there).
long rl_test_malloc_calls() { return g_malloc_calls.load(); }

namespace skyisle::rl {
namespace {

// Loss L = sum_b,o c[b,o] * y[b,o] in double (c fixed random), so dL/dy = c.
double loss_of(Mlp& net, const std::vector<float>& x, const std::vector<float>& c, int B) {
  const float* y = net.forward(x.data(), B);
  double s = 0.0;
  for (size_t i = 0; i < c.size(); ++i) s += double(c[i]) * double(y[i]);
  return s;
}

struct Fixture {
  Mlp net{MlpShape{5, {7, 6}, 3}, 8};
  std::vector<float> x, c;
  int B = 4;
  Fixture() {
    sim::Rng rng(42);
    net.init(rng);
    // Non-zero biases so the bias gradients and ReLU masks are exercised.
    for (const MlpTensor& t : net.tensors())
      if (t.shape.size() == 1)
        for (size_t i = 0; i < t.size; ++i) net.params()[t.offset + i] = rng.uniform(-0.3f, 0.3f);
    x.resize(size_t(B) * 5);
    c.resize(size_t(B) * 3);
    for (float& v : x) v = rng.uniform(-1.0f, 1.0f);
    for (float& v : c) v = rng.uniform(-1.0f, 1.0f);
  }
};

TEST(Mlp, ParameterCountAndTensorLayout) {
  Mlp net(MlpShape{5, {7, 6}, 3}, 8);
  EXPECT_EQ(net.num_params(), size_t(5 * 7 + 7 + 7 * 6 + 6 + 6 * 3 + 3));
  ASSERT_EQ(net.tensors().size(), 6u);
  EXPECT_EQ(net.tensors()[0].name, "layer0.weight");
  EXPECT_EQ(net.tensors()[0].shape, (std::vector<int>{7, 5}));
  EXPECT_EQ(net.tensors()[1].offset, 35u);
  EXPECT_EQ(net.tensors()[5].name, "layer2.bias");
  EXPECT_EQ(net.tensors()[5].offset + 3, net.num_params());
}

TEST(Mlp, ForwardMatchesHandComputedRowMajorWeights) {
  // 2 -> 2 (ReLU) -> 1, W stored [out][in].
  Mlp net(MlpShape{2, {2}, 1}, 2);
  float* p = net.params();
  const float w0[4] = {1.0f, 2.0f, -1.0f, 0.5f};  // h0 = x0 + 2 x1, h1 = -x0 + 0.5 x1
  const float b0[2] = {0.1f, -0.2f};
  const float w1[2] = {3.0f, -2.0f};
  const float b1 = 0.25f;
  std::copy(w0, w0 + 4, p);
  std::copy(b0, b0 + 2, p + 4);
  std::copy(w1, w1 + 2, p + 6);
  p[8] = b1;
  const float x[4] = {1.0f, 1.0f, -2.0f, 1.0f};
  const float* y = net.forward(x, 2);
  // row 0: h = relu(3.1, -0.7) = (3.1, 0) -> 9.3 + 0.25
  EXPECT_NEAR(y[0], 9.55f, 1e-5f);
  // row 1: h = relu(0.1, 2.3) -> 0.3 - 4.6 + 0.25
  EXPECT_NEAR(y[1], -4.05f, 1e-5f);
}

TEST(Mlp, GlorotUniformInitAndZeroBiases) {
  Mlp net(MlpShape{200, {64}, 64}, 1);
  sim::Rng rng(7);
  net.init(rng);
  const MlpTensor& w = net.tensors()[0];
  const double a = std::sqrt(6.0 / (200 + 64));
  double sum2 = 0.0, maxabs = 0.0;
  for (size_t i = 0; i < w.size; ++i) {
    const double v = net.params()[w.offset + i];
    sum2 += v * v;
    maxabs = std::max(maxabs, std::fabs(v));
  }
  EXPECT_LE(maxabs, a);
  EXPECT_GT(maxabs, 0.99 * a);
  // Var of U(-a, a) is a^2 / 3; 12800 draws -> ~1.2 % standard error.
  EXPECT_NEAR(sum2 / double(w.size), a * a / 3.0, 0.05 * a * a / 3.0);
  for (const MlpTensor& t : net.tensors()) {
    if (t.shape.size() != 1) continue;
    for (size_t i = 0; i < t.size; ++i) EXPECT_EQ(net.params()[t.offset + i], 0.0f);
  }
}

TEST(Mlp, ParameterGradientMatchesFiniteDifferences) {
  Fixture f;
  f.net.zero_grad();
  loss_of(f.net, f.x, f.c, f.B);
  f.net.backward(f.c.data(), f.B);
  std::vector<float> analytic(f.net.grads(), f.net.grads() + f.net.num_params());
  const float h = 1e-3f;
  double worst = 0.0;
  for (size_t i = 0; i < f.net.num_params(); ++i) {
    const float keep = f.net.params()[i];
    f.net.params()[i] = keep + h;
    const double lp = loss_of(f.net, f.x, f.c, f.B);
    f.net.params()[i] = keep - h;
    const double lm = loss_of(f.net, f.x, f.c, f.B);
    f.net.params()[i] = keep;
    const double fd = (lp - lm) / (2.0 * h);
    const double err = std::fabs(fd - analytic[i]) / std::max(1.0, std::fabs(fd));
    worst = std::max(worst, err);
  }
  EXPECT_LT(worst, 2e-3) << "max relative gradient error over " << f.net.num_params() << " params";
}

TEST(Mlp, InputGradientMatchesFiniteDifferences) {
  Fixture f;
  loss_of(f.net, f.x, f.c, f.B);
  const float* dx = f.net.backward(f.c.data(), f.B, /*accumulate_param_grads=*/false);
  std::vector<float> analytic(dx, dx + f.x.size());
  const float h = 1e-3f;
  double worst = 0.0;
  for (size_t i = 0; i < f.x.size(); ++i) {
    std::vector<float> xp = f.x, xm = f.x;
    xp[i] += h;
    xm[i] -= h;
    const double fd = (loss_of(f.net, xp, f.c, f.B) - loss_of(f.net, xm, f.c, f.B)) / (2.0 * h);
    worst = std::max(worst, std::fabs(fd - analytic[i]) / std::max(1.0, std::fabs(fd)));
  }
  EXPECT_LT(worst, 2e-3);
  // With accumulate_param_grads = false nothing was accumulated.
  for (size_t i = 0; i < f.net.num_params(); ++i) ASSERT_EQ(f.net.grads()[i], 0.0f);
}

TEST(Mlp, InputGradientRangeEqualsTheFullGradientsColumns) {
  Fixture f;
  loss_of(f.net, f.x, f.c, f.B);
  const float* full = f.net.backward(f.c.data(), f.B, false);
  std::vector<float> all(full, full + f.x.size());
  const float* part = f.net.input_grad_range(f.c.data(), f.B, 2, 3);  // columns 2..4 of 5
  for (int b = 0; b < f.B; ++b)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(part[b * 3 + k], all[b * 5 + 2 + k], 1e-6f) << b << "," << k;
  for (size_t i = 0; i < f.net.num_params(); ++i) ASSERT_EQ(f.net.grads()[i], 0.0f);
  EXPECT_THROW(f.net.input_grad_range(f.c.data(), f.B, 3, 3), std::invalid_argument);
}

TEST(Mlp, BackwardAccumulatesAndSkipsInputGradOnRequest) {
  Fixture f;
  f.net.zero_grad();
  loss_of(f.net, f.x, f.c, f.B);
  f.net.backward(f.c.data(), f.B);
  std::vector<float> once(f.net.grads(), f.net.grads() + f.net.num_params());
  EXPECT_EQ(f.net.backward(f.c.data(), f.B, true, /*need_input_grad=*/false), nullptr);
  for (size_t i = 0; i < once.size(); ++i) EXPECT_NEAR(f.net.grads()[i], 2.0f * once[i], 1e-6f);
}

// A lean network (input_grad_cols >= 0: a centralised critic) computes exactly
// what the full one does in place, holds no copy of its wide input, and refuses
// what its smaller workspace cannot hold; its allocation is far smaller.
TEST(Mlp, LeanNetworkMatchesTheFullOneAndRefusesWhatItCannotHold) {
  const int B = 64, in = 3000;
  Mlp full(MlpShape{in, {64, 64}, 1}, B), lean(MlpShape{in, {64, 64}, 1}, B, 36);
  sim::Rng rng(8);
  full.init(rng);
  lean.copy_params_from(full);
  AlignedFloats x(size_t(B) * in);
  for (auto& v : x) v = rng.uniform(-1, 1);
  std::vector<float> d(B);
  for (auto& v : d) v = rng.uniform(-1, 1);
  const float* yf = full.forward_in_place(x.data(), B);
  std::vector<float> qf(yf, yf + B);
  const float* yl = lean.forward_in_place(x.data(), B);
  for (int b = 0; b < B; ++b) ASSERT_EQ(qf[size_t(b)], yl[b]) << b;
  full.zero_grad();
  lean.zero_grad();
  full.backward(d.data(), B, true, false);
  lean.backward(d.data(), B, true, false);
  for (size_t i = 0; i < full.num_params(); ++i) ASSERT_EQ(full.grads()[i], lean.grads()[i]) << i;
  const float* gf = full.input_grad_range(d.data(), B, 2900, 36);
  std::vector<float> cols(gf, gf + size_t(B) * 36);
  const float* gl = lean.input_grad_range(d.data(), B, 2900, 36);
  for (size_t i = 0; i < cols.size(); ++i) ASSERT_EQ(cols[i], gl[i]) << i;
  EXPECT_THROW(lean.forward(x.data(), B), std::logic_error);
  EXPECT_THROW(lean.input_grad_range(d.data(), B, 2900, 37), std::logic_error);
  EXPECT_THROW(lean.backward(d.data(), B, false, true), std::logic_error);
  // Workspace: the full network holds 3 x B x in floats for the input (a copy and
  // two backward buffers); the lean one none of them.
  EXPECT_GE(full.workspace_floats(), size_t(3) * B * in);
  EXPECT_EQ(lean.workspace_floats(), size_t(B) * (64 + 64 + 1) + 2 * size_t(B) * 64);
}

TEST(Mlp, ForwardBackwardDoNotAllocateAtCriticScale) {
  // 10v10 critic shape at batch 256 (the hot path), plus an actor.
  const int B = 256, in = 1960;
  Mlp critic(MlpShape{in, {64, 64}, 1}, B), actor(MlpShape{160, {64, 64}, 36}, B);
  sim::Rng rng(3);
  critic.init(rng);
  actor.init(rng);
  std::vector<float> x(size_t(B) * in, 0.1f), d(B, 1.0f), xa(size_t(B) * 160, 0.2f), da(size_t(B) * 36, 0.5f);
  critic.forward(x.data(), B);  // warm-up (nothing lazy is expected, but be fair)
  const long before = g_malloc_calls.load();
  for (int it = 0; it < 3; ++it) {
    critic.forward(x.data(), B);
    critic.backward(d.data(), B);
    critic.backward(d.data(), B, false, true);
    critic.input_grad_range(d.data(), B, 1800, 36);
    actor.forward(xa.data(), B);
    actor.backward(da.data(), B);
    critic.soft_update_from(critic, 0.5f);
  }
  EXPECT_EQ(g_malloc_calls.load() - before, 0);
}

TEST(Mlp, SoftUpdateAndCopy) {
  Mlp a(MlpShape{3, {4}, 2}, 1), b(MlpShape{3, {4}, 2}, 1);
  sim::Rng r1(1), r2(2);
  a.init(r1);
  b.init(r2);
  std::vector<float> before(b.params(), b.params() + b.num_params());
  b.soft_update_from(a, 0.01f);
  for (size_t i = 0; i < before.size(); ++i)
    EXPECT_NEAR(b.params()[i], 0.01f * a.params()[i] + 0.99f * before[i], 1e-7f);
  b.copy_params_from(a);
  for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(b.params()[i], a.params()[i]);
  Mlp c(MlpShape{3, {5}, 2}, 1);
  EXPECT_THROW(c.soft_update_from(a, 0.5f), std::invalid_argument);
}

TEST(Mlp, RejectsBatchOverWorkspaceAndMismatchedBackward) {
  Mlp net(MlpShape{3, {4}, 2}, 4);
  std::vector<float> x(5 * 3, 0.1f), d(5 * 2, 1.0f);
  EXPECT_THROW(net.forward(x.data(), 5), std::invalid_argument);
  net.forward(x.data(), 2);
  EXPECT_THROW(net.backward(d.data(), 3), std::invalid_argument);
}

}  // namespace
}  // namespace skyisle::rl

namespace skyisle::rl {
namespace {

TEST(Mlp, ResultsDoNotDependOnCallerBufferAlignment) {
  // Determinism (preamble): same inputs at different addresses give the same bits.
  Mlp net(MlpShape{37, {64, 64}, 5}, 16);
  sim::Rng rng(12);
  net.init(rng);
  std::vector<float> store(16 * 37 + 8), dstore(16 * 5 + 8);
  sim::Rng r2(13);
  std::vector<float> x(16 * 37), d(16 * 5);
  for (float& v : x) v = r2.uniform(-1, 1);
  for (float& v : d) v = r2.uniform(-1, 1);
  std::vector<float> out0, dx0, g0;
  for (int shift = 0; shift < 4; ++shift) {
    std::copy(x.begin(), x.end(), store.begin() + shift);
    std::copy(d.begin(), d.end(), dstore.begin() + shift);
    net.zero_grad();
    const float* y = net.forward(store.data() + shift, 16);
    std::vector<float> out(y, y + 16 * 5);
    const float* dx = net.backward(dstore.data() + shift, 16);
    std::vector<float> dxv(dx, dx + 16 * 37), g(net.grads(), net.grads() + net.num_params());
    if (shift == 0) {
      out0 = out;
      dx0 = dxv;
      g0 = g;
    } else {
      EXPECT_EQ(out, out0) << "shift " << shift;
      EXPECT_EQ(dxv, dx0) << "shift " << shift;
      EXPECT_EQ(g, g0) << "shift " << shift;
    }
  }
}

TEST(Mlp, ForwardInPlaceEqualsForwardBitForBit) {
  // The update's critics read their input in place (no copy): same outputs,
  // same parameter and input gradients as the copying forward, for an aligned x.
  Mlp a(MlpShape{37, {64, 64}, 1}, 32), b(MlpShape{37, {64, 64}, 1}, 32);
  sim::Rng rng(21);
  a.init(rng);
  b.copy_params_from(a);
  AlignedFloats x(32 * 37);
  std::vector<float> d(32);
  for (float& v : x) v = rng.uniform(-1, 1);
  for (float& v : d) v = rng.uniform(-1, 1);
  a.zero_grad();
  b.zero_grad();
  const float* ya = a.forward(x.data(), 32);
  const float* yb = b.forward_in_place(x.data(), 32);
  for (int r = 0; r < 32; ++r) EXPECT_EQ(ya[r], yb[r]);
  const float* da = a.backward(d.data(), 32);
  const float* db = b.backward(d.data(), 32);
  for (int k = 0; k < 32 * 37; ++k) ASSERT_EQ(da[k], db[k]) << k;
  for (size_t k = 0; k < a.num_params(); ++k) ASSERT_EQ(a.grads()[k], b.grads()[k]) << k;
}

}  // namespace
}  // namespace skyisle::rl
