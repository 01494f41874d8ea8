// tests/rl/test_ppo_loss.cpp — the PPO loss over hybrid heads (rl/ppo_loss.h):
// finite-difference checks of its gradients w.r.t. means, log-std, logits and
// the value (clipped surrogate, clipped value loss, both entropies), and tests
// that fail when the clip is never applied or the advantages are not normalised.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rl/ppo_loss.h"

namespace skyisle::rl {
namespace {

// 2 continuous | radar 3 | jammer 4 | attack 3 (a fighter's layout, small).
HeadLayout fighter() {
  HeadLayout h;
  h.continuous = 2;
  h.radar = {2, 3};
  h.jammer = {5, 4};
  h.attack = {9, 3};
  h.size = 12;
  h.discrete = {h.radar, h.jammer, h.attack};
  h.num_discrete = 3;
  return h;
}

struct Batch {
  HeadLayout h = fighter();
  int B = 4;
  std::vector<float> raw, log_std = {-0.3f, 0.2f}, u, logp, adv, v, vold, target;
  std::vector<int32_t> choice;
  Batch() {
    sim::Rng rng(7);
    raw.resize(size_t(B * h.size));
    for (float& x : raw) x = rng.uniform(-1.0f, 1.0f);
    u.resize(size_t(B * 2));
    choice.resize(size_t(B * kPpoDiscreteSlots));
    logp.resize(size_t(B));
    for (int b = 0; b < B; ++b)
      logp[size_t(b)] = float(sample_hybrid(h, raw.data() + b * h.size, log_std.data(), rng, u.data() + b * 2,
                                            choice.data() + b * kPpoDiscreteSlots));
    // Ratios away from the clip's kinks: rows 0 and 2 inside [0.8, 1.2], row 1
    // clipped (r = 1.5 with A > 0), row 3 clipped below (r = 0.6 with A < 0).
    const float shift[] = {0.1f, -0.405f, -0.05f, 0.51f};
    for (int b = 0; b < B; ++b) logp[size_t(b)] += shift[b];
    adv = {1.5f, 2.0f, -0.7f, -2.5f};
    v = {0.3f, -0.2f, 1.0f, 0.0f};
    vold = {0.25f, 0.5f, 0.0f, 0.05f};  // row 1 and 2: |v - vold| > clip
    target = {1.0f, -1.0f, -0.5f, 0.7f};
  }
  PpoRows rows() const {
    return {B, raw.data(), log_std.data(), u.data(), choice.data(), logp.data(), adv.data(), v.data(), vold.data(),
            target.data()};
  }
};

double loss_of(const Batch& b, const PpoLossConfig& cfg, AdvantageStats st) {
  std::vector<float> dr(size_t(b.B * b.h.size)), dls(2, 0.0f), dv(size_t(b.B));
  return ppo_loss(b.h, cfg, b.rows(), st, 0.25f, dr.data(), dls.data(), dv.data(), nullptr);
}

void check_gradients(const PpoLossConfig& cfg) {
  Batch b;
  const AdvantageStats st = advantage_stats(b.adv.data(), b.B);
  std::vector<float> dr(size_t(b.B * b.h.size)), dls(2, 0.0f), dv(size_t(b.B));
  ppo_loss(b.h, cfg, b.rows(), st, 0.25f, dr.data(), dls.data(), dv.data(), nullptr);
  const float h = 1e-3f;
  auto fd = [&](float& x) {
    const float x0 = x;
    x = x0 + h;
    const double lp = loss_of(b, cfg, st);
    x = x0 - h;
    const double lm = loss_of(b, cfg, st);
    x = x0;
    return (lp - lm) / (2.0 * h);
  };
  for (size_t k = 0; k < b.raw.size(); ++k) EXPECT_NEAR(dr[k], fd(b.raw[k]), 2e-3) << "raw " << k;
  for (size_t k = 0; k < 2; ++k) EXPECT_NEAR(dls[k], fd(b.log_std[k]), 2e-3) << "log_std " << k;
  for (size_t k = 0; k < size_t(b.B); ++k) EXPECT_NEAR(dv[k], fd(b.v[k]), 2e-3) << "value " << k;
}

TEST(PpoLoss, GradientMatchesFiniteDifferences) {
  PpoLossConfig cfg;  // clipped surrogate, clipped value loss, entropy 0.01
  check_gradients(cfg);
}

TEST(PpoLoss, GradientMatchesFiniteDifferencesUnclippedValueStrongEntropy) {
  PpoLossConfig cfg;
  cfg.value_clip = 0;
  cfg.entropy_coef = 0.5f;   // both entropies matter in the check
  cfg.value_coef = 0.7f;
  check_gradients(cfg);
}

TEST(PpoLoss, EntropyOfBothHeadKinds) {
  Batch b;
  b.B = 1;
  std::fill(b.raw.begin(), b.raw.end(), 0.0f);  // uniform categoricals
  PpoLossConfig cfg;
  cfg.value_coef = 0;
  cfg.entropy_coef = 1;
  PpoLossStats s;
  std::vector<float> dr(size_t(b.h.size)), dls(2, 0.0f), dv(1);
  ppo_loss(b.h, cfg, b.rows(), {0, 1}, 1.0f, dr.data(), dls.data(), dv.data(), &s);
  const double gauss = 2 * 1.41893853320467274 + (-0.3 + 0.2);
  EXPECT_NEAR(s.entropy, gauss + std::log(3.0) + std::log(4.0) + std::log(3.0), 1e-5);
}

// A row whose ratio is past 1 + clip with A > 0 contributes -(1 + clip) Â and no
// policy gradient; one inside contributes -r Â. Fails when the clip is never applied.
TEST(PpoLoss, ClipIsApplied) {
  Batch b;
  PpoLossConfig cfg;
  cfg.value_coef = 0;
  cfg.entropy_coef = 0;
  const AdvantageStats st = advantage_stats(b.adv.data(), b.B);
  std::vector<float> dr(size_t(b.B * b.h.size)), dls(2, 0.0f), dv(size_t(b.B));
  PpoLossStats s;
  ppo_loss(b.h, cfg, b.rows(), st, 1.0f, dr.data(), dls.data(), dv.data(), &s);
  EXPECT_EQ(s.clipped, 2.0);  // rows 1 and 3
  for (int k = 0; k < b.h.size; ++k) {
    EXPECT_EQ(dr[size_t(b.h.size + k)], 0.0f) << "row 1 column " << k;
    EXPECT_EQ(dr[size_t(3 * b.h.size + k)], 0.0f) << "row 3 column " << k;
  }
  double nonzero = 0;
  for (int k = 0; k < b.h.size; ++k) nonzero += std::abs(dr[size_t(k)]);
  EXPECT_GT(nonzero, 0.0);
  // Row 1 alone: its loss is the clipped term.
  Batch one = b;
  one.B = 1;
  one.raw.erase(one.raw.begin(), one.raw.begin() + b.h.size);
  one.u.erase(one.u.begin(), one.u.begin() + 2);
  one.choice.erase(one.choice.begin(), one.choice.begin() + kPpoDiscreteSlots);
  for (auto* x : {&one.logp, &one.adv, &one.v, &one.vold, &one.target}) x->erase(x->begin());
  const double ahat = (b.adv[1] - st.mean) / (st.std + 1e-8);
  EXPECT_NEAR(loss_of(one, cfg, st) / 0.25, -(1.0 + cfg.clip) * ahat, 1e-5);
}

// The loss normalises the advantages with the round's statistics: an affine change
// of every advantage (with its statistics) leaves loss and gradients unchanged,
// and at ratio 1 the surrogate's mean is 0. Fails when the advantages are used raw.
TEST(PpoLoss, AdvantagesAreNormalised) {
  Batch b;
  for (int k = 0; k < b.B; ++k) b.logp[size_t(k)] = float(hybrid_log_prob(b.h, b.raw.data() + k * b.h.size,
                                                                           b.log_std.data(), b.u.data() + k * 2,
                                                                           b.choice.data() + k * kPpoDiscreteSlots));
  PpoLossConfig cfg;
  cfg.value_coef = 0;
  cfg.entropy_coef = 0;
  PpoLossStats s;
  std::vector<float> dr(size_t(b.B * b.h.size)), dls(2, 0.0f), dv(size_t(b.B));
  ppo_loss(b.h, cfg, b.rows(), advantage_stats(b.adv.data(), b.B), 1.0f, dr.data(), dls.data(), dv.data(), &s);
  EXPECT_NEAR(s.policy, 0.0, 1e-5);  // -sum Â at r = 1
  Batch c = b;
  for (float& a : c.adv) a = 10.0f * a + 5.0f;
  std::vector<float> dr2(dr.size()), dls2(2, 0.0f), dv2(dv.size());
  PpoLossStats s2;
  ppo_loss(c.h, cfg, c.rows(), advantage_stats(c.adv.data(), c.B), 1.0f, dr2.data(), dls2.data(), dv2.data(), &s2);
  EXPECT_NEAR(s2.policy, s.policy, 1e-5);
  for (size_t k = 0; k < dr.size(); ++k) EXPECT_NEAR(dr2[k], dr[k], 1e-5) << k;
  const AdvantageStats st = advantage_stats(c.adv.data(), c.B);
  EXPECT_NEAR(st.mean, 5.0 + 10.0 * (1.5 + 2.0 - 0.7 - 2.5) / 4, 1e-5);
}

TEST(PpoLoss, SampledLogProbAndActionVector) {
  Batch b;
  sim::Rng rng(3);
  float u[2];
  int32_t ch[3];
  const double lp = sample_hybrid(b.h, b.raw.data(), b.log_std.data(), rng, u, ch);
  EXPECT_NEAR(lp, hybrid_log_prob(b.h, b.raw.data(), b.log_std.data(), u, ch), 1e-9);
  std::vector<float> av(size_t(b.h.size));
  hybrid_action_vector(b.h, u, ch, av.data());
  EXPECT_FLOAT_EQ(av[0], std::tanh(u[0]));
  EXPECT_EQ(av[size_t(b.h.radar.offset + ch[0])], 1.0f);
  EXPECT_EQ(av[size_t(b.h.attack.offset + ch[2])], 1.0f);
  // Categorical samples follow the softmax: a logit far above the rest wins.
  Batch c = b;
  c.raw[size_t(c.h.jammer.offset + 2)] = 30.0f;
  for (int k = 0; k < 50; ++k) {
    sample_hybrid(c.h, c.raw.data(), c.log_std.data(), rng, u, ch);
    EXPECT_EQ(ch[1], 2);
  }
}

// The learner trains each value network as a task of its own: the policy part
// (rows.value null) and ppo_value_loss together give one call's gradients and
// losses, bit for bit, for both value-loss forms.
TEST(PpoLoss, PolicyAndValuePartsAddUpToTheWholeLoss) {
  for (const float value_clip : {0.2f, 0.0f}) {
    PpoLossConfig cfg;
    cfg.value_clip = value_clip;
    cfg.value_coef = 0.7f;
    Batch b;
    const AdvantageStats st = advantage_stats(b.adv.data(), b.B);
    const size_t R = size_t(b.B * b.h.size);
    std::vector<float> dr(R), dls(2, 0.0f), dv(size_t(b.B)), dr2(R), dls2(2, 0.0f), dv2(size_t(b.B), -9.0f);
    PpoLossStats whole, pol, val;
    const double l = ppo_loss(b.h, cfg, b.rows(), st, 0.25f, dr.data(), dls.data(), dv.data(), &whole);
    PpoRows pr = b.rows();
    pr.value = pr.old_value = pr.target = nullptr;
    const double lp = ppo_loss(b.h, cfg, pr, st, 0.25f, dr2.data(), dls2.data(), nullptr, &pol);
    const double lv = ppo_value_loss(cfg, b.B, b.v.data(), b.vold.data(), b.target.data(), 0.25f, dv2.data(), &val);
    EXPECT_NEAR(lp + lv, l, 1e-12);
    EXPECT_EQ(dr2, dr);
    EXPECT_EQ(dls2, dls);
    EXPECT_EQ(dv2, dv);
    EXPECT_EQ(pol.value, 0.0);
    EXPECT_EQ(pol.policy, whole.policy);
    EXPECT_EQ(pol.entropy, whole.entropy);
    EXPECT_NEAR(val.value, whole.value, 1e-12);
    EXPECT_GT(val.value, 0.0);
  }
}

}  // namespace
}  // namespace skyisle::rl
