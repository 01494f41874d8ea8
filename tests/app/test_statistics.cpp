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
  EXPECT_NEAR(t_critical_95(1000), 1.960, 1e-3);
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
