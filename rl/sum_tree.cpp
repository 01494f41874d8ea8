// rl/sum_tree.cpp — sum/min segment tree over priorities (Schaul et al. 2016).
#include "rl/sum_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyisle::rl {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

SumTree::SumTree(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("SumTree: capacity must be positive");
  leaves_ = 1;
  while (leaves_ < capacity) leaves_ <<= 1;
  sum_.assign(2 * leaves_, 0.0);
  min_.assign(2 * leaves_, kInf);
}

void SumTree::clear() {
  std::fill(sum_.begin(), sum_.end(), 0.0);
  std::fill(min_.begin(), min_.end(), kInf);
  max_ever_ = 0.0;
  nonzero_ = 0;
}

void SumTree::set(size_t i, double p) {
  if (i >= capacity_) throw std::invalid_argument("SumTree::set: leaf " + std::to_string(i) + " out of range");
  if (!(p >= 0.0) || !std::isfinite(p))
    throw std::invalid_argument("SumTree::set: priority must be finite and >= 0");
  size_t n = leaves_ + i;
  if (sum_[n] > 0.0) --nonzero_;
  if (p > 0.0) ++nonzero_;
  sum_[n] = p;
  min_[n] = p > 0.0 ? p : kInf;
  max_ever_ = std::max(max_ever_, p);
  // Recompute the path from children (not += delta) so sums never accumulate drift.
  for (n >>= 1; n >= 1; n >>= 1) {
    sum_[n] = sum_[2 * n] + sum_[2 * n + 1];
    min_[n] = std::min(min_[2 * n], min_[2 * n + 1]);
  }
}

size_t SumTree::find(double prefix) const {
  if (!(prefix >= 0.0)) prefix = 0.0;
  size_t n = 1;
  while (n < leaves_) {
    const double left = sum_[2 * n];
    const double right = sum_[2 * n + 1];
    // Descend into a non-empty child; rounding can put `prefix` past the left sum
    // of a node whose right subtree is empty, so an empty side is never taken.
    if ((prefix < left && left > 0.0) || right <= 0.0) {
      n = 2 * n;
    } else {
      prefix -= left;
      n = 2 * n + 1;
    }
  }
  return std::min(n - leaves_, capacity_ - 1);
}

void stratified_sample(const SumTree& tree, int B, double beta, sim::Rng& rng, uint32_t* indices,
                       float* weights) {
  const double total = tree.total();
  if (!(total > 0.0) || tree.count_nonzero() == 0)
    throw std::logic_error("stratified_sample: the tree holds no sampleable leaf");
  const double seg = total / double(B);
  // max_j w_j = (N p_min / total)^-beta; w_i / max w = (p_i / p_min)^-beta.
  const double p_min = tree.min_nonzero();
  for (int j = 0; j < B; ++j) {
    const double u = (double(j) + rng.uniform_double()) * seg;
    const size_t i = tree.find(u);
    indices[j] = uint32_t(i);
    if (weights) {
      const double p = tree.get(i);
      weights[j] = float(std::pow(p / p_min, -beta));
    }
  }
}

}  // namespace skyisle::rl
