// app/statistics.cpp — see statistics.h.
#include "app/statistics.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace skyisle::app {

double t_critical_95(int dof) {
  // Quantile t_{0.975, dof}: exact to 3 decimals up to 30 degrees of freedom.
  static constexpr double table[] = {0,      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                     2.306,  2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                     2.120,  2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                     2.064,  2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0;
  if (dof <= 30) return table[dof];
  // Beyond 30 the printed tables give 40, 60, 120 and infinity; between them the
  // quantile is nearly linear in 1/dof (the standard way to read such a table),
  // which stays within 1e-3 of the exact value where linear-in-dof is 0.016 off.
  struct Knot {
    double dof, t;
  };
  static constexpr Knot knots[] = {{30, 2.042}, {40, 2.021}, {60, 2.000}, {120, 1.980}};
  constexpr double t_infinity = 1.960;
  const double inv = 1.0 / dof;
  for (size_t i = 0; i + 1 < std::size(knots); ++i) {
    const Knot a = knots[i], b = knots[i + 1];
    if (dof <= b.dof) return a.t + (b.t - a.t) * (1.0 / a.dof - inv) / (1.0 / a.dof - 1.0 / b.dof);
  }
  const Knot last = knots[std::size(knots) - 1];
  return t_infinity + (last.t - t_infinity) * inv * last.dof;
}

MeanCi mean_ci95(const std::vector<double>& xs) {
  MeanCi r;
  r.n = int(xs.size());
  if (xs.empty()) return r;
  double s = 0;
  for (double x : xs) s += x;
  r.mean = s / r.n;
  r.lo = r.hi = r.mean;
  if (r.n < 2) return r;
  double ss = 0;
  for (double x : xs) ss += (x - r.mean) * (x - r.mean);
  r.stddev = std::sqrt(ss / (r.n - 1));
  const double half = t_critical_95(r.n - 1) * r.stddev / std::sqrt(double(r.n));
  r.lo = r.mean - half;
  r.hi = r.mean + half;
  return r;
}

MeanCi wilson_ci95(int k, int n) {
  MeanCi r;
  r.n = n;
  if (n <= 0) return r;
  const double z = 1.959964, p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  r.mean = p;
  // Clamped: rounding can put the bounds a hair outside [0, 1] at k = 0 or k = n.
  r.lo = std::clamp(centre - half, 0.0, 1.0);
  r.hi = std::clamp(centre + half, 0.0, 1.0);
  r.stddev = std::sqrt(p * (1 - p));
  return r;
}

MeanCi clamp_ci(MeanCi m, double lo, double hi) {
  m.lo = std::clamp(m.lo, lo, hi);
  m.hi = std::clamp(m.hi, lo, hi);
  return m;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace skyisle::app
