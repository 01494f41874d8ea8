// tests/app/test_statistics.cpp — the confidence intervals the reports print.
#include <gtest/gtest.h>

#include "app/statistics.h"

using namespace skyisle::app;

TEST(Statistics, MeanCiMatchesHandComputedStudentT) {
  // xs = 1, 2, 3, 4, 5: mean 3, s = sqrt(2.5) = 1.5811, t(0.975, 4) = 2.776,
  // half-width = 2.776 * 1.5811 / sqrt(5) = 1.9630.
  MeanCi m = mean_ci95({1, 2, 3, 4, 5});
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.stddev, 1.58114, 1e-5);
  EXPECT_NEAR(m.hi - m.mean, 1.9630, 1e-3);
  EXPECT_NEAR(m.mean - m.lo, 1.9630, 1e-3);
}

TEST(Statistics, SingleValueHasNoSpread) {
  MeanCi m = mean_ci95({7.5});
  EXPECT_EQ(m.n, 1);
  EXPECT_DOUBLE_EQ(m.lo, 7.5);
  EXPECT_DOUBLE_EQ(m.hi, 7.5);
  EXPECT_EQ(mean_ci95({}).n, 0);
}

TEST(Statistics, TCriticalValues) {
  EXPECT_NEAR(t_critical_95(1), 12.706, 1e-3);
  EXPECT_NEAR(t_critical_95(2), 4.303, 1e-3);
  EXPECT_NEAR(t_critical_95(1000), 1.9623, 1e-3);  // not yet the normal 1.960
}

TEST(Statistics, TCriticalBetweenTabulatedDegreesOfFreedom) {
  // t_{0.975} from standard tables (to 4 decimals) at degrees of freedom the
  // table does not list: an interpolation that runs the wrong way between its
  // knots, or ends at 1.960 too early, is off by more than 0.002 somewhere.
  struct Known {
    int dof;
    double t;
  };
  for (const Known k : {Known{31, 2.0395}, Known{35, 2.0301}, Known{40, 2.0211}, Known{45, 2.0141},
                        Known{50, 2.0086}, Known{59, 2.0010}, Known{60, 2.0003}, Known{70, 1.9944},
                        Known{80, 1.9901}, Known{100, 1.9840}, Known{120, 1.9799}, Known{150, 1.9759},
                        Known{200, 1.9719}, Known{500, 1.9647}, Known{100000, 1.9600}})
    EXPECT_NEAR(t_critical_95(k.dof), k.t, 2e-3) << "dof " << k.dof;
  // Monotone: more degrees of freedom, a narrower interval.
  for (int d = 1; d < 400; ++d) EXPECT_GE(t_critical_95(d), t_critical_95(d + 1)) << "dof " << d;
}

TEST(Statistics, WilsonIntervalForRates) {
  // 8 of 10: Wilson 95 % = [0.4902, 0.9433].
  MeanCi w = wilson_ci95(8, 10);
  EXPECT_DOUBLE_EQ(w.mean, 0.8);
  EXPECT_NEAR(w.lo, 0.4902, 1e-3);
  EXPECT_NEAR(w.hi, 0.9433, 1e-3);
  // 0 of 20 still has a non-zero upper bound.
  MeanCi z = wilson_ci95(0, 20);
  EXPECT_NEAR(z.lo, 0.0, 1e-12);
  EXPECT_GT(z.hi, 0.1);
}

TEST(Statistics, WilsonIntervalIsClampedToUnitRange) {
  // 20 of 20: Wilson 95 % = [0.8389, 1]; the upper bound is exactly 1, never above.
  MeanCi all = wilson_ci95(20, 20);
  EXPECT_DOUBLE_EQ(all.mean, 1.0);
  EXPECT_NEAR(all.lo, 0.8389, 1e-3);
  EXPECT_LE(all.hi, 1.0);
  EXPECT_NEAR(all.hi, 1.0, 1e-12);
  // 0 of 1: [0, 0.7935]; the lower bound is not negative.
  MeanCi one = wilson_ci95(0, 1);
  EXPECT_GE(one.lo, 0.0);
  EXPECT_NEAR(one.hi, 0.7935, 1e-3);
  // 50 of 100: [0.4038, 0.5962] (symmetric around one half).
  MeanCi half = wilson_ci95(50, 100);
  EXPECT_NEAR(half.lo, 0.4038, 1e-3);
  EXPECT_NEAR(half.hi, 0.5962, 1e-3);
  for (int k = 0; k <= 7; ++k) {
    MeanCi m = wilson_ci95(k, 7);
    EXPECT_GE(m.lo, 0.0) << k;
    EXPECT_LE(m.hi, 1.0) << k;
    EXPECT_LE(m.lo, m.mean) << k;
    EXPECT_GE(m.hi, m.mean) << k;
  }
}

TEST(Statistics, ClampCiCutsTheIntervalNotTheMean) {
  MeanCi m = clamp_ci(mean_ci95({0.4, 1.0}), 0.0, 1.0);  // t-interval 0.7 +- 3.81
  EXPECT_DOUBLE_EQ(m.mean, 0.7);
  EXPECT_DOUBLE_EQ(m.lo, 0.0);
  EXPECT_DOUBLE_EQ(m.hi, 1.0);
}

// The benchmarks' median: middle value, mean of the two middle ones, 0 for none.
TEST(Statistics, MedianOfOddEvenAndEmpty) {
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({}), 0.0);
}
