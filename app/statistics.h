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
// Wilson score interval for k successes in n trials.
MeanCi wilson_ci95(int successes, int trials);

}  // namespace skyisle::app
