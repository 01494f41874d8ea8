// tests/sim/test_frequency_predictor.cpp — the order-2 online model of enemy
// radar hopping (paper 3.3 (2)) and the per-emitter history that feeds it.
#include <gtest/gtest.h>

#include <vector>

#include "sim/policy/frequency_predictor.h"
#include "sim/world/random.h"

namespace skyisle::sim {
namespace {

// Feeds an emitter that hops through `cycle` every `dwell` steps, observed every step.
void feed_cycle(EmitterHistory& h, FrequencyPredictor& m, const std::vector<int>& cycle, int dwell,
                int first_step, int steps) {
  for (int s = first_step; s < first_step + steps; ++s)
    h.observe(s, cycle[size_t((s / dwell) % int(cycle.size()))], m);
}

TEST(FrequencyPredictor, CountsGiveEmpiricalProbabilities) {
  FrequencyPredictor m(10);
  m.observe(1, 2, 3);
  m.observe(1, 2, 3);
  m.observe(1, 2, 3);
  m.observe(1, 2, 7);
  EXPECT_EQ(m.samples(1, 2), 4);
  EXPECT_DOUBLE_EQ(m.probability(1, 2, 3), 0.75);
  EXPECT_DOUBLE_EQ(m.probability(1, 2, 7), 0.25);
  const FrequencyPrediction p = m.predict(1, 2);
  EXPECT_EQ(p.frequency, 3);
  EXPECT_DOUBLE_EQ(p.probability, 0.75);
  EXPECT_EQ(m.predict(2, 1).frequency, 0);  // unseen context: no prediction
  m.observe(0, 2, 3);                        // 0 = unknown, ignored
  m.observe(1, 2, 11);                       // out of range for K = 10, ignored
  EXPECT_EQ(m.total_samples(), 4);
  m.clear();
  EXPECT_EQ(m.total_samples(), 0);
  EXPECT_EQ(m.samples(1, 2), 0);
}

TEST(FrequencyPredictor, PeriodicSequencePredictedWithCertainty) {
  FrequencyPredictor m(10);
  EmitterHistory h;
  const std::vector<int> cycle{3, 7, 1, 9, 5};
  // Two full cycles of 5 hops, 8 steps each.
  feed_cycle(h, m, cycle, 8, 0, 2 * 5 * 8);
  EXPECT_EQ(h.dwell(), 8);
  for (size_t i = 0; i < cycle.size(); ++i) {
    const int a = cycle[i], b = cycle[(i + 1) % 5], c = cycle[(i + 2) % 5];
    const FrequencyPrediction p = m.predict(a, b);
    EXPECT_EQ(p.frequency, c) << a << "," << b;
    EXPECT_DOUBLE_EQ(p.probability, 1.0);
  }
  // At step 80 the emitter is on cycle[0] (since 80); at step 87 still, at 88
  // it hops to cycle[1]: predict_at knows both the timing and the next value.
  feed_cycle(h, m, cycle, 8, 80, 1);
  EXPECT_EQ(h.predict_at(87, m).frequency, 3);
  EXPECT_DOUBLE_EQ(h.predict_at(87, m).probability, 1.0);
  EXPECT_EQ(h.predict_at(88, m).frequency, 7);
  EXPECT_DOUBLE_EQ(h.predict_at(88, m).probability, 1.0);
  EXPECT_EQ(h.predict_at(96, m).frequency, 1);  // two hops ahead, chained
}

TEST(FrequencyPredictor, ProbabilityTendsToOneDespiteOccasionalNoise) {
  FrequencyPredictor m(10);
  const std::vector<int> cycle{2, 4, 6, 8, 10, 1};
  Rng rng(7);
  // 40 cycles; 10 % of samples replaced by a random third frequency.
  for (int rep = 0; rep < 40; ++rep) {
    for (size_t i = 0; i < cycle.size(); ++i) {
      int c = cycle[(i + 2) % cycle.size()];
      if (rng.uniform() < 0.1f) c = 1 + int(rng.below(10));
      m.observe(cycle[i], cycle[(i + 1) % cycle.size()], c);
    }
  }
  EXPECT_EQ(m.predict(2, 4).frequency, 6);
  EXPECT_GT(m.predict(2, 4).probability, 0.8);
  EXPECT_GT(m.predict(8, 10).probability, 0.8);
}

TEST(FrequencyPredictor, RandomHoppingStaysUncertain) {
  FrequencyPredictor m(10);
  EmitterHistory h;
  Rng rng(3);
  for (int s = 0; s < 20000; ++s) h.observe(s, 1 + int(rng.below(10)), m);
  double worst = 0;
  for (int a = 1; a <= 10; ++a)
    for (int b = 1; b <= 10; ++b)
      if (m.samples(a, b) > 0) worst = std::max(worst, m.predict(a, b).probability);
  EXPECT_LT(worst, 0.35);  // ~1/9 expected; never confident enough to spot-jam (> 0.5)
}

TEST(EmitterHistory, GapsBreakTheChainUntilDwellIsKnown) {
  FrequencyPredictor m(10);
  EmitterHistory h;
  // Observed only every 3rd step, dwell unknown: no sample can be trusted.
  const std::vector<int> cycle{1, 2, 3, 4};
  for (int s = 0; s < 200; s += 3) h.observe(s, cycle[size_t((s / 8) % 4)], m);
  EXPECT_EQ(m.total_samples(), 0);
  EXPECT_EQ(h.dwell(), 0);
  // Continuous observation learns the dwell; then gaps <= dwell are accepted.
  feed_cycle(h, m, cycle, 8, 200, 40);
  EXPECT_EQ(h.dwell(), 8);
  const int before = m.total_samples();
  for (int s = 240; s < 400; s += 4) h.observe(s, cycle[size_t((s / 8) % 4)], m);
  EXPECT_GT(m.total_samples(), before + 10);
  EXPECT_DOUBLE_EQ(m.predict(1, 2).probability, 1.0);
  EXPECT_EQ(m.predict(1, 2).frequency, 3);
}

TEST(EmitterHistory, UnknownTimingIsACoinFlip) {
  FrequencyPredictor m(10);
  EmitterHistory h;
  h.observe(5, 4, m);
  const FrequencyPrediction p = h.predict_at(6, m);
  EXPECT_EQ(p.frequency, 4);
  EXPECT_DOUBLE_EQ(p.probability, 0.5);
  h.observe(6, 0, m);  // not observed: ignored
  EXPECT_EQ(h.last_observed_step(), 5);
  EXPECT_DOUBLE_EQ(h.predict_at(7, m).probability, 0.25);  // two steps: 0.5^2
}

TEST(EmitterHistory, StaysBeforeTheFirstHopRaiseConfidence) {
  FrequencyPredictor m(10);
  EmitterHistory h;
  for (int s = 0; s < 7; ++s) h.observe(s, 4, m);  // 6 stays, no change
  EXPECT_EQ(h.dwell(), 0);
  EXPECT_DOUBLE_EQ(h.predict_at(7, m).probability, 7.0 / 8.0);
  // A radar that hops at random every step is never trusted enough to spot-jam.
  FrequencyPredictor m2(10);
  EmitterHistory r;
  Rng rng(5);
  int f = 1;
  for (int s = 0; s < 400; ++s) {
    f = 1 + (f + int(rng.below(9))) % 10;  // always a different frequency
    r.observe(s, f, m2);
  }
  EXPECT_EQ(r.dwell(), 1);
  EXPECT_LT(r.predict_at(400, m2).probability, 0.5);
}

}  // namespace
}  // namespace skyisle::sim
