// Tests for rl/gumbel_softmax: values, Gumbel-max frequencies, and
// finite-difference checks of every backward/loss gradient.
#include "rl/gumbel_softmax.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace skyisle::rl {
namespace {

// Max relative error between analytic gradient g and central differences of f.
double fd_error(std::vector<float>& x, const std::function<double()>& f, const std::vector<float>& g,
                float h = 1e-3f) {
  double worst = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const float keep = x[i];
    x[i] = keep + h;
    const double fp = f();
    x[i] = keep - h;
    const double fm = f();
    x[i] = keep;
    const double fd = (fp - fm) / (2.0 * h);
    worst = std::max(worst, std::fabs(fd - g[i]) / std::max(1.0, std::fabs(fd)));
  }
  return worst;
}

TEST(GumbelSoftmax, SoftmaxValuesAndStrides) {
  // Two heads side by side in a row of stride 5: [a a a | b b].
  const float logits[10] = {0, 0, 0, 9, 9, 1, 2, 3, 9, 9};
  float y[6];
  softmax_rows(logits, 2, 3, 5, 1.0f, y, 3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(y[k], 1.0f / 3.0f, 1e-6f);
  const double z = std::exp(1.0) + std::exp(2.0) + std::exp(3.0);
  EXPECT_NEAR(y[3], std::exp(1.0) / z, 1e-6);
  EXPECT_NEAR(y[5], std::exp(3.0) / z, 1e-6);
}

TEST(GumbelSoftmax, ArgmaxOfSampleFollowsSoftmaxProbabilities) {
  // Gumbel-max trick: argmax(l + g) ~ softmax(l); 100k draws per check.
  const int K = 4, N = 100000;
  const float logits[K] = {0.5f, -1.0f, 1.5f, 0.0f};
  float p[K];
  softmax_rows(logits, 1, K, K, 1.0f, p, K);
  sim::Rng rng(123);
  std::vector<int> count(K, 0);
  float y[K];
  for (int i = 0; i < N; ++i) {
    gumbel_softmax_sample(logits, 1, K, K, 1.0f, rng, y, K);
    float s = 0;
    for (float v : y) s += v;
    ASSERT_NEAR(s, 1.0f, 1e-5f);
    ++count[argmax(y, K)];
  }
  for (int k = 0; k < K; ++k) {
    const double f = double(count[k]) / N;
    // 5 standard errors of a binomial frequency.
    EXPECT_NEAR(f, p[k], 5.0 * std::sqrt(p[k] * (1 - p[k]) / N)) << "choice " << k;
  }
}

TEST(GumbelSoftmax, SampleIsDeterministicGivenRngState) {
  const float logits[3] = {0.1f, 0.2f, 0.3f};
  float a[3], b[3];
  sim::Rng r1(9), r2(9);
  gumbel_softmax_sample(logits, 1, 3, 3, 1.0f, r1, a, 3);
  gumbel_softmax_sample(logits, 1, 3, 3, 1.0f, r2, b, 3);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a[k], b[k]);
}

TEST(GumbelSoftmax, SoftmaxBackwardMatchesFiniteDifferences) {
  const int B = 3, K = 5;
  const float T = 0.7f;
  sim::Rng rng(5);
  std::vector<float> z(B * K), c(B * K), y(B * K), g(B * K);
  for (float& v : z) v = rng.uniform(-2.0f, 2.0f);
  for (float& v : c) v = rng.uniform(-1.0f, 1.0f);
  // Fixed Gumbel noise folded into z: the backward is w.r.t. the perturbed logits.
  auto loss = [&]() {
    softmax_rows(z.data(), B, K, K, T, y.data(), K);
    double s = 0;
    for (int i = 0; i < B * K; ++i) s += double(c[i]) * y[i];
    return s;
  };
  loss();
  softmax_backward(y.data(), c.data(), B, K, K, T, g.data(), K);
  EXPECT_LT(fd_error(z, loss, g), 1e-3);
}

TEST(GumbelSoftmax, OneHotArgmax) {
  const float y[6] = {0.1f, 0.7f, 0.2f, 0.5f, 0.2f, 0.3f};
  float o[6];
  one_hot_argmax(y, 2, 3, 3, o, 3);
  const float expect[6] = {0, 1, 0, 1, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(o[i], expect[i]);
}

TEST(GumbelSoftmax, CrossEntropyValueAndGradient) {
  const int B = 4, K = 6;
  std::vector<float> uniform(B * K, 0.0f), g(B * K);
  const int targets[B] = {0, 5, 2, 3};
  EXPECT_NEAR(softmax_cross_entropy(uniform.data(), targets, B, K, K, g.data(), K), std::log(6.0), 1e-6);
  sim::Rng rng(11);
  std::vector<float> z(B * K);
  for (float& v : z) v = rng.uniform(-3.0f, 3.0f);
  softmax_cross_entropy(z.data(), targets, B, K, K, g.data(), K, 2.0f);
  auto loss = [&]() { return 2.0 * softmax_cross_entropy(z.data(), targets, B, K, K, nullptr, K); };
  EXPECT_LT(fd_error(z, loss, g), 1e-3);
  const int bad[B] = {0, 6, 0, 0};
  EXPECT_THROW(softmax_cross_entropy(z.data(), bad, B, K, K, g.data(), K), std::invalid_argument);
}

TEST(GumbelSoftmax, LogitRegulariserValueAndGradient) {
  const int B = 2, K = 3;
  std::vector<float> z = {1, -2, 3, 0.5f, 0, -1}, g(B * K, 0.0f);
  const float L = logit_regulariser(z.data(), B, K, K, 1e-3f, g.data(), K);
  EXPECT_NEAR(L, 1e-3 * (1 + 4 + 9 + 0.25 + 0 + 1) / 6.0, 1e-9);
  auto loss = [&]() { return double(logit_regulariser(z.data(), B, K, K, 1e-3f, nullptr, K)); };
  EXPECT_LT(fd_error(z, loss, g, 1e-2f), 1e-4);
}

TEST(GumbelSoftmax, TanhAndMseGradients) {
  const int B = 3, K = 2;
  sim::Rng rng(3);
  std::vector<float> x(B * K), t(B * K), y(B * K), dy(B * K), dx(B * K);
  for (float& v : x) v = rng.uniform(-2.0f, 2.0f);
  for (float& v : t) v = rng.uniform(-1.0f, 1.0f);
  // L = mse(tanh(x), t)
  auto loss = [&]() {
    tanh_forward(x.data(), B, K, K, y.data(), K);
    return double(mse_loss(y.data(), t.data(), B, K, K, K, nullptr, K));
  };
  loss();
  mse_loss(y.data(), t.data(), B, K, K, K, dy.data(), K);
  tanh_backward(y.data(), dy.data(), B, K, K, dx.data(), K);
  EXPECT_LT(fd_error(x, loss, dx), 1e-3);
  const float p[2] = {1.0f, 3.0f}, q[2] = {0.0f, 1.0f};
  EXPECT_FLOAT_EQ(mse_loss(p, q, 1, 2, 2, 2, nullptr, 2), 2.5f);
}

}  // namespace
}  // namespace skyisle::rl

namespace skyisle::rl {
namespace {

TEST(GumbelSoftmax, AUniformDrawOfZeroStillGivesEveryClassAChance) {
  // uniform() returns exactly 0 once in 2^24 draws; log(-log(0)) is infinite, so
  // the sampler keeps u inside [1e-7, 1 - 1e-7] and every class a positive,
  // finite probability. Seed 30181604's first draw is that 0 (found by search).
  constexpr uint64_t kSeedWhoseFirstDrawIsZero = 30181604;
  ASSERT_EQ(sim::Rng(kSeedWhoseFirstDrawIsZero).uniform(), 0.0f);
  sim::Rng rng(kSeedWhoseFirstDrawIsZero);
  const float logits[3] = {0.0f, 0.0f, 0.0f};
  float y[3] = {};
  gumbel_softmax_sample(logits, 1, 3, 3, 1.0f, rng, y, 3);
  float sum = 0.0f;
  for (float p : y) {
    EXPECT_TRUE(std::isfinite(p));
    EXPECT_GT(p, 0.0f);
    sum += p;
  }
  EXPECT_NEAR(sum, 1.0f, 1e-5f);
}

}  // namespace
}  // namespace skyisle::rl
