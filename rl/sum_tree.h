// rl/sum_tree.h — the sum tree of proportional prioritized replay (Schaul et al.
// 2016, PER section 3.3), with a min tree beside it for the IS-weight normaliser.
//
// Precision: node sums are DOUBLE. With 5e5 leaves of p^alpha in float, prefix
// sums would lose ~1e-7 relative per add and the sampled frequencies of small
// priorities would drift; double keeps the error below 1e-12 of the total.
// A leaf of priority 0 is never returned by find() (not-yet-sampleable slots).
// Capacity is rounded up to a power of two internally; leaves >= capacity are 0.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/world/random.h"

namespace skyisle::rl {

class SumTree {
 public:
  SumTree() = default;
  explicit SumTree(size_t capacity);

  size_t capacity() const { return capacity_; }
  // Sets leaf i to p (p >= 0, finite; throws std::invalid_argument otherwise). O(log N).
  void set(size_t i, double p);
  double get(size_t i) const { return sum_[leaves_ + i]; }
  double total() const { return sum_[1]; }
  // Smallest non-zero leaf (+inf when all leaves are zero).
  double min_nonzero() const { return min_[1]; }
  // Largest value ever passed to set() (running max; starts at 0).
  double max_ever() const { return max_ever_; }
  // Number of leaves with p > 0.
  size_t count_nonzero() const { return nonzero_; }
  // Leaf i such that prefix sum of leaves [0, i) <= prefix < prefix sum [0, i],
  // for prefix in [0, total()). Out-of-range prefixes are clamped; always returns
  // a leaf with p > 0 when total() > 0. O(log N).
  size_t find(double prefix) const;
  void clear();
  size_t memory_bytes() const { return (sum_.size() + min_.size()) * sizeof(double); }

 private:
  size_t capacity_ = 0, leaves_ = 0;
  std::vector<double> sum_, min_;   // 1-based heap layout, 2*leaves_ nodes
  double max_ever_ = 0.0;
  size_t nonzero_ = 0;
};

// Stratified proportional sampling (Schaul et al. appendix B.2.1): the range
// [0, total) is split into B equal segments and one value is drawn uniformly in
// each, so a batch covers the distribution evenly. Writes B leaf indices and the
// IS weights w_i = (N P(i))^-beta / max_j w_j, with N = tree.count_nonzero(),
// P(i) = p_i / total and max_j w_j = (N p_min / total)^-beta (p_min over the whole
// tree, so weights are in (0, 1] and comparable across batches).
// Throws std::logic_error if the tree is empty. One rng.uniform_double() per row.
void stratified_sample(const SumTree& tree, int B, double beta, sim::Rng& rng, uint32_t* indices,
                       float* weights);

}  // namespace skyisle::rl
