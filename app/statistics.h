// app/statistics.h — the summary statistics the reports print: mean with a 95 %
// Student-t confidence interval (across seeds or missions) and Wilson intervals
// for rates. The paper gives no spread; we always do.
#pragma once
#include <vector>

namespace skyisle::app {

struct MeanCi {
  double mean = 0, lo = 0, hi = 0;  // lo/hi: 95 % CI (equal to mean when n < 2)
  double stddev = 0;
  int n = 0;
};

// Two-sided 95 % Student-t critical value for `dof` degrees of freedom.
double t_critical_95(int dof);
MeanCi mean_ci95(const std::vector<double>& xs);
// Wilson score interval for k successes in n trials (z = 1.96), within [0, 1];
// mean = k / n. Used for every rate (win, capture, loss, draw) the reports print.
MeanCi wilson_ci95(int successes, int trials);
// The interval of a quantity known to lie in [lo, hi] (a preservation rate in
// [0, 1], a count >= 0), cut to that range; the mean is unchanged.
MeanCi clamp_ci(MeanCi m, double lo, double hi);
// The median the benchmarks quote: the middle value, the mean of the two middle
// ones for an even count, 0 for none.
double median(std::vector<double> v);

}  // namespace skyisle::app
