// sim/policy/frequency_predictor.cpp — order-2 online model of radar hopping (paper 3.3 (2)).
#include "sim/policy/frequency_predictor.h"

#include <algorithm>
#include <climits>
#include <cmath>

namespace skyisle::sim {

void FrequencyPredictor::reset(int frequencies) {
  k_ = std::max(frequencies, 1);
  counts_.assign(size_t(k_) * size_t(k_) * size_t(k_), 0u);
  totals_.assign(size_t(k_) * size_t(k_), 0u);
  total_ = 0;
}

void FrequencyPredictor::clear() {
  std::fill(counts_.begin(), counts_.end(), 0u);
  std::fill(totals_.begin(), totals_.end(), 0u);
  total_ = 0;
}

void FrequencyPredictor::observe(int f2, int f1, int f0) {
  if (!valid(f2) || !valid(f1) || !valid(f0)) return;
  const size_t ctx = size_t(f2 - 1) * size_t(k_) + size_t(f1 - 1);
  ++counts_[ctx * size_t(k_) + size_t(f0 - 1)];
  ++totals_[ctx];
  ++total_;
}

int FrequencyPredictor::samples(int f2, int f1) const {
  if (!valid(f2) || !valid(f1)) return 0;
  return int(totals_[size_t(f2 - 1) * size_t(k_) + size_t(f1 - 1)]);
}

double FrequencyPredictor::probability(int f2, int f1, int f0) const {
  const int n = samples(f2, f1);
  if (n == 0 || !valid(f0)) return 0.0;
  const size_t ctx = size_t(f2 - 1) * size_t(k_) + size_t(f1 - 1);
  return double(counts_[ctx * size_t(k_) + size_t(f0 - 1)]) / double(n);
}

FrequencyPrediction FrequencyPredictor::predict(int f2, int f1) const {
  FrequencyPrediction p;
  const int n = samples(f2, f1);
  if (n == 0) return p;
  const size_t base = (size_t(f2 - 1) * size_t(k_) + size_t(f1 - 1)) * size_t(k_);
  uint32_t best = 0;
  for (int f = 0; f < k_; ++f) {
    if (counts_[base + size_t(f)] > best) {
      best = counts_[base + size_t(f)];
      p.frequency = f + 1;
    }
  }
  p.probability = double(best) / double(n);
  p.samples = n;
  return p;
}

void EmitterHistory::reset() { *this = EmitterHistory{}; }

void EmitterHistory::observe(int step, int frequency, FrequencyPredictor& model) {
  if (frequency <= 0 || frequency > model.frequencies()) return;  // nothing sensed this step
  const int gap = last_obs_step_ < 0 ? INT_MAX : step - last_obs_step_;
  if (gap <= 0) return;  // the same step twice
  // Hops of one emitter are `dwell` steps apart, so a gap of at most `dwell`
  // steps hides at most one hop; without a learnt dwell only a gap of one step
  // proves that no frequency was missed.
  const bool continuous = gap == 1 || (dwell_ > 0 && gap <= dwell_);
  if (last_freq_ == 0 || !continuous) {
    // The chain of consecutive frequencies is broken: start a new one.
    last_freq_ = frequency;
    prev1_ = 0;
    change_step_ = -1;
    last_obs_step_ = step;
    return;
  }
  last_obs_step_ = step;
  if (gap == 1) ++(frequency == last_freq_ ? stays_ : changes_);
  if (frequency == last_freq_) return;
  // A change last_freq_ -> frequency: with the one before, a paper 3.3 sample.
  if (prev1_ != 0) model.observe(prev1_, last_freq_, frequency);
  const bool exact = gap == 1;
  // Dwell = steps spent on last_freq_, measurable when both its first and its
  // last step were observed.
  if (exact && change_step_ >= 0) dwell_ = step - change_step_;
  prev1_ = last_freq_;
  last_freq_ = frequency;
  change_step_ = exact ? step : -1;
}

FrequencyPrediction EmitterHistory::predict_at(int step, const FrequencyPredictor& model) const {
  FrequencyPrediction out;
  if (last_freq_ == 0 || step <= last_obs_step_) {
    out.frequency = last_freq_;
    out.probability = last_freq_ == 0 ? 0.0 : 1.0;
    return out;
  }
  if (dwell_ > 0 && change_step_ >= 0) {
    // Known timing: count the hops between the last change and `step`, and
    // chain the order-2 model through them.
    const int hops = (step - change_step_) / dwell_;
    int a = prev1_, b = last_freq_;
    double p = 1.0;
    int n = INT_MAX;
    for (int h = 0; h < hops; ++h) {
      const FrequencyPrediction next = model.predict(a, b);
      if (next.frequency == 0) return FrequencyPrediction{};
      p *= next.probability;
      n = std::min(n, next.samples);
      a = b;
      b = next.frequency;
    }
    out.frequency = b;
    out.probability = p;
    out.samples = hops == 0 ? 0 : n;
    return out;
  }
  // Unknown phase: with a learnt dwell the chance that no hop happened within
  // the elapsed steps is about 1 - elapsed/dwell; without one, the rule of
  // succession on the stays/changes seen, once per elapsed step.
  out.frequency = last_freq_;
  const int elapsed = step - last_obs_step_;
  const double stay = double(stays_ + 1) / double(stays_ + changes_ + 2);
  out.probability = dwell_ > 0 ? std::max(0.0, 1.0 - double(elapsed) / double(dwell_))
                               : std::pow(stay, double(elapsed));
  return out;
}

}  // namespace skyisle::sim
