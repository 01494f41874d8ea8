// sim/policy/frequency_predictor.h — the online order-2 model of enemy radar frequency
// hopping that feeds the rule-based expert's jammer (paper 3.3 (2)):
//   "Obtain changes in the radar frequency of an enemy aircraft, using the
//    changes over three consecutive time points as a sample; combine the first
//    two frequencies as features in time order, predict and store the
//    probability distribution of the third frequency."
// A sample is three consecutive *distinct* frequencies (f_{t-2}, f_{t-1}, f_t)
// of one emitter, t counting frequency changes (hops), not simulation steps.
// FrequencyPredictor stores counts n(f_t | f_{t-2}, f_{t-1}) shared by all
// emitters of the enemy team (one team-wide hop pattern is learnt from every
// radar at once); EmitterHistory turns one emitter's per-step observations into
// samples and also learns its dwell time (steps per frequency), so the expert
// can predict the frequency at the very step its jamming will act.
#pragma once
#include <cstdint>
#include <vector>

namespace skyisle::sim {

struct FrequencyPrediction {
  int frequency = 0;        // 1..K, 0 = no prediction
  double probability = 0;   // estimated P(frequency)
  int samples = 0;          // samples behind the estimate
};

class FrequencyPredictor {
 public:
  explicit FrequencyPredictor(int frequencies = 10) { reset(frequencies); }
  // Sizes the table for K frequency points (allocates) and clears it.
  void reset(int frequencies);
  // Forgets every sample; no allocation.
  void clear();
  int frequencies() const { return k_; }

  // One sample f2 -> f1 -> f0 (oldest first), each 1..K; others are ignored.
  void observe(int f2, int f1, int f0);
  // argmax_f P(f | f2, f1) with its empirical probability; ties go to the lowest
  // frequency. frequency = 0 when (f2, f1) was never followed by anything.
  FrequencyPrediction predict(int f2, int f1) const;
  double probability(int f2, int f1, int f0) const;
  int samples(int f2, int f1) const;
  int total_samples() const { return total_; }

 private:
  int k_ = 0;
  int total_ = 0;
  std::vector<uint32_t> counts_;  // [(f2-1)*K + (f1-1)]*K + (f0-1)
  std::vector<uint32_t> totals_;  // [(f2-1)*K + (f1-1)]
  bool valid(int f) const { return f >= 1 && f <= k_; }
};

// What one team knows of one enemy emitter's frequency over time.
class EmitterHistory {
 public:
  void reset();
  // Called once per step with the frequency observed at `step` (0 = nothing
  // observed: radar off, out of passive range, or dead). Complete triples of
  // changes go into `model`.
  void observe(int step, int frequency, FrequencyPredictor& model);

  int current() const { return last_freq_; }          // last observed frequency (0 none)
  int last_observed_step() const { return last_obs_step_; }
  int dwell() const { return dwell_; }                 // learnt steps per frequency, 0 unknown
  int previous() const { return prev1_; }              // frequency before current, 0 unknown

  // Frequency the emitter will use at `step` (> last observation): the current
  // one until the learnt dwell runs out, then the model's prediction of the next
  // hop. Without a learnt dwell the timing is unknown: the current frequency
  // keeps Laplace's rule-of-succession probability (stays + 1) / (steps + 2)
  // per elapsed step, from the step-to-step stays and changes seen so far.
  FrequencyPrediction predict_at(int step, const FrequencyPredictor& model) const;

 private:
  int last_freq_ = 0;      // frequency at last_obs_step_
  int prev1_ = 0;          // frequency before last_freq_ in an unbroken chain (0 broken)
  int last_obs_step_ = -1;
  int change_step_ = -1;   // first step on last_freq_, when the change was seen exactly
  bool chain_exact_ = false;  // observed without gaps since change_step_
  int dwell_ = 0;
  int stays_ = 0, changes_ = 0;  // consecutive-step observations without / with a change
};

}  // namespace skyisle::sim
