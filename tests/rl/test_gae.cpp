// tests/rl/test_gae.cpp — GAE(lambda) over [T][C] storage (rl/gae.h): a hand-
// computed episode pair (one truncated, one terminated), and the wiring of the
// value targets to their own step.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rl/gae.h"
#include "rl/value_normaliser.h"

namespace skyisle::rl {
namespace {

// Two streams, step-major [T = 3][C = 2]: stream 0 runs 3 steps and is truncated
// (bootstrap 10 from its final observation), stream 1 runs 2 steps and terminates.
struct Episode {
  std::vector<float> r = {1, 0.5f, 2, -1, 3, 0};   // r[t*2+c]
  std::vector<float> v = {4, 2, 5, 1, 6, 0};
  std::vector<float> last = {10, 7};  // stream 1's 7 must not be read (terminated)
  std::vector<int> len = {3, 2};
  std::vector<SegmentEnd> end = {SegmentEnd::Truncated, SegmentEnd::Terminated};
  GaeInput in(double gamma, double lambda) const {
    GaeInput g;
    g.T = 3;
    g.C = 2;
    g.reward = r.data();
    g.value = v.data();
    g.last_value = last.data();
    g.len = len.data();
    g.end = end.data();
    g.gamma = gamma;
    g.lambda = lambda;
    return g;
  }
};

TEST(Gae, HandComputedEpisodesWithTruncationAndTermination) {
  Episode ep;
  std::vector<float> adv(6, -99), ret(6, -99);
  compute_gae(ep.in(0.9, 0.8), adv.data(), ret.data());
  // Stream 0 (r = 1, 2, 3; V = 4, 5, 6; truncated, V_3 = 10):
  //   d2 = 3 + 0.9*10 - 6 = 6            A2 = 6
  //   d1 = 2 + 0.9*6 - 5 = 2.4           A1 = 2.4 + 0.72*6 = 6.72
  //   d0 = 1 + 0.9*5 - 4 = 1.5           A0 = 1.5 + 0.72*6.72 = 6.3384
  EXPECT_NEAR(adv[4], 6.0, 1e-5);
  EXPECT_NEAR(adv[2], 6.72, 1e-5);
  EXPECT_NEAR(adv[0], 6.3384, 1e-5);
  EXPECT_NEAR(ret[4], 12.0, 1e-5);
  EXPECT_NEAR(ret[2], 11.72, 1e-5);
  EXPECT_NEAR(ret[0], 10.3384, 1e-5);
  // Stream 1 (r = 0.5, -1; V = 2, 1; terminated: V_2 = 0, its last_value 7 unused):
  //   d1 = -1 + 0 - 1 = -2               A1 = -2
  //   d0 = 0.5 + 0.9*1 - 2 = -0.6        A0 = -0.6 + 0.72*(-2) = -2.04
  EXPECT_NEAR(adv[3], -2.0, 1e-5);
  EXPECT_NEAR(adv[1], -2.04, 1e-5);
  EXPECT_NEAR(ret[3], -1.0, 1e-5);
  EXPECT_NEAR(ret[1], -0.04, 1e-5);
  // The row past stream 1's end is left alone.
  EXPECT_EQ(adv[5], -99.0f);
  EXPECT_EQ(ret[5], -99.0f);
}

TEST(Gae, TruncationBootstrapsAndTerminationDoesNot) {
  Episode ep;
  std::vector<float> a(6), r(6), a2(6), r2(6);
  compute_gae(ep.in(0.9, 0.8), a.data(), r.data());
  ep.last = {20, 70};
  compute_gae(ep.in(0.9, 0.8), a2.data(), r2.data());
  // Truncated stream 0 moves with its bootstrap: its last step by gamma * 10.
  EXPECT_NEAR(r2[4] - r[4], 9.0, 1e-5);
  // Terminated stream 1 does not.
  EXPECT_EQ(r2[1], r[1]);
  EXPECT_EQ(r2[3], r[3]);
}

// The wiring test: with lambda = 0 the target of step t is r_t + gamma V_{t+1}
// and with lambda = 1 it is the discounted return plus the bootstrap, whatever
// V is; any mix-up of steps (V_t for V_{t+1}, A_t + V_{t+1}, ...) breaks one.
TEST(Gae, ValueTargetsComeFromTheirOwnStep) {
  Episode ep;
  std::vector<float> a(6), r(6);
  compute_gae(ep.in(0.9, 0.0), a.data(), r.data());
  EXPECT_NEAR(r[0], 1 + 0.9 * 5, 1e-5);
  EXPECT_NEAR(r[2], 2 + 0.9 * 6, 1e-5);
  EXPECT_NEAR(r[4], 3 + 0.9 * 10, 1e-5);
  EXPECT_NEAR(a[0], 1 + 0.9 * 5 - 4, 1e-5);
  EXPECT_NEAR(r[1], 0.5 + 0.9 * 1, 1e-5);
  compute_gae(ep.in(0.9, 1.0), a.data(), r.data());
  EXPECT_NEAR(r[0], 1 + 0.9 * 2 + 0.81 * 3 + 0.729 * 10, 1e-4);
  EXPECT_NEAR(r[2], 2 + 0.9 * 3 + 0.81 * 10, 1e-4);
  EXPECT_NEAR(r[1], 0.5 + 0.9 * -1, 1e-5);
  // The same targets whatever the values are (lambda = 1 is Monte Carlo).
  ep.v = {40, 20, -5, 3, 0.5f, 9};
  std::vector<float> a2(6), r2(6);
  compute_gae(ep.in(0.9, 1.0), a2.data(), r2.data());
  for (int k : {0, 1, 2, 3, 4}) EXPECT_NEAR(r2[k], r[k], 1e-4) << k;
}

TEST(Gae, ValueNormaliserMergesBatchesExactly) {
  const std::vector<float> x = {1, 2, 3, 10, -4, 0.5f, 7};
  ValueNormaliser all, parts;
  all.update(x.data(), 7);
  parts.update(x.data(), 3);
  parts.update(x.data() + 3, 4);
  double m = 0;
  for (float f : x) m += f;
  m /= 7;
  double var = 0;
  for (float f : x) var += (f - m) * (f - m);
  EXPECT_NEAR(all.mean(), m, 1e-12);
  EXPECT_NEAR(all.std(), std::sqrt(var / 7), 1e-12);
  EXPECT_NEAR(parts.mean(), all.mean(), 1e-12);
  EXPECT_NEAR(parts.std(), all.std(), 1e-12);
  EXPECT_NEAR(all.denormalise(all.normalise(5.0)), 5.0, 1e-5);
  ValueNormaliser fresh;
  EXPECT_EQ(fresh.std(), 1.0);
  EXPECT_EQ(fresh.normalise(3.0), 3.0f);
}

}  // namespace
}  // namespace skyisle::rl
