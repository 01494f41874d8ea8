// rl/value_normaliser.h — running mean and std-dev of the value targets (Yu et
// al. 2022, MAPPO, section 3 "Value normalization"; PopArt-free: the statistics
// move, the value network's output layer is not rescaled). The value network
// predicts normalised values; GAE reads them de-normalised and the value loss
// compares them with normalised targets. Exact running moments over every target
// seen (Chan et al. parallel merge, double); state = (count, mean, M2).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace skyisle::rl {

class ValueNormaliser {
 public:
  // Merges a batch of n targets into the running moments.
  void update(const float* x, int64_t n) {
    if (n <= 0) return;
    double s = 0;
    for (int64_t i = 0; i < n; ++i) s += x[i];
    const double bm = s / double(n);
    double m2 = 0;
    for (int64_t i = 0; i < n; ++i) m2 += (x[i] - bm) * (x[i] - bm);
    const double tot = count_ + double(n), d = bm - mean_;
    mean_ += d * double(n) / tot;
    m2_ += m2 + d * d * count_ * double(n) / tot;
    count_ = tot;
  }
  double mean() const { return mean_; }
  // 1 before any target; at least 1e-4 (constant targets).
  double std() const { return count_ > 0 ? std::sqrt(std::max(m2_ / count_, 1e-8)) : 1.0; }
  float normalise(double v) const { return float((v - mean_) / std()); }
  double denormalise(float v) const { return double(v) * std() + mean_; }
  // Checkpoint state: count, mean, M2.
  void get(double* s) const { s[0] = count_, s[1] = mean_, s[2] = m2_; }
  void set(const double* s) { count_ = s[0], mean_ = s[1], m2_ = s[2]; }

 private:
  double count_ = 0, mean_ = 0, m2_ = 0;
};

}  // namespace skyisle::rl
