// Tests for rl/sum_tree: sums, prefix search, min/max tracking, stratified sampling.
#include "rl/sum_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace skyisle::rl {
namespace {

TEST(SumTree, TotalsAndPrefixSearch) {
  SumTree t(5);  // padded to 8 leaves internally
  const double p[5] = {1.0, 0.0, 2.0, 3.0, 4.0};
  for (int i = 0; i < 5; ++i) t.set(i, p[i]);
  EXPECT_DOUBLE_EQ(t.total(), 10.0);
  EXPECT_EQ(t.count_nonzero(), 4u);
  EXPECT_EQ(t.find(0.0), 0u);
  EXPECT_EQ(t.find(0.999), 0u);
  EXPECT_EQ(t.find(1.0), 2u);   // leaf 1 is empty: skipped
  EXPECT_EQ(t.find(2.999), 2u);
  EXPECT_EQ(t.find(3.0), 3u);
  EXPECT_EQ(t.find(6.0), 4u);
  EXPECT_EQ(t.find(9.9999), 4u);
  EXPECT_EQ(t.find(10.0), 4u);  // clamped, never the empty padding
  EXPECT_EQ(t.find(1e9), 4u);
  EXPECT_EQ(t.find(-1.0), 0u);
  t.set(3, 0.5);
  EXPECT_DOUBLE_EQ(t.total(), 7.5);
  EXPECT_DOUBLE_EQ(t.min_nonzero(), 0.5);
  EXPECT_DOUBLE_EQ(t.max_ever(), 4.0);
  t.set(3, 0.0);
  EXPECT_DOUBLE_EQ(t.min_nonzero(), 1.0);
  EXPECT_EQ(t.count_nonzero(), 3u);
}

TEST(SumTree, RejectsBadInput) {
  SumTree t(4);
  EXPECT_THROW(t.set(4, 1.0), std::invalid_argument);
  EXPECT_THROW(t.set(0, -1.0), std::invalid_argument);
  EXPECT_THROW(t.set(0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(SumTree(0), std::invalid_argument);
  sim::Rng rng(1);
  uint32_t idx[2];
  float w[2];
  EXPECT_THROW(stratified_sample(t, 2, 0.4, rng, idx, w), std::logic_error);
}

TEST(SumTree, NoDriftAfterManyUpdates) {
  SumTree t(1000);
  sim::Rng rng(4);
  std::vector<double> p(1000, 0.0);
  for (int it = 0; it < 200000; ++it) {
    const uint32_t i = rng.below(1000);
    p[i] = rng.uniform_double();
    t.set(i, p[i]);
  }
  double s = 0;
  for (double v : p) s += v;
  EXPECT_NEAR(t.total(), s, 1e-9);
}

TEST(SumTree, StratifiedSamplingFrequenciesAndWeights) {
  const int N = 20;
  SumTree t(N);
  std::vector<double> p(N);
  double total = 0;
  for (int i = 0; i < N; ++i) {
    p[i] = 0.1 + i * i;  // spread of ~4000x
    t.set(i, p[i]);
    total += p[i];
  }
  sim::Rng rng(77);
  std::vector<int> count(N, 0);
  const int B = 256, rounds = 400;  // 102,400 draws
  std::vector<uint32_t> idx(B);
  std::vector<float> w(B);
  const double beta = 0.4;
  for (int r = 0; r < rounds; ++r) {
    stratified_sample(t, B, beta, rng, idx.data(), w.data());
    for (int j = 0; j < B; ++j) {
      ++count[idx[j]];
      ASSERT_NEAR(w[j], std::pow(p[idx[j]] / 0.1, -beta), 1e-5);
    }
  }
  double chi2 = 0;
  for (int i = 0; i < N; ++i) {
    const double e = double(B) * rounds * p[i] / total;
    chi2 += (count[i] - e) * (count[i] - e) / e;
  }
  // chi-square, 19 dof: 43.8 is the 0.001 critical value.
  EXPECT_LT(chi2, 43.8);
}

}  // namespace
}  // namespace skyisle::rl
