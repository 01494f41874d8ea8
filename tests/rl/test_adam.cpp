// Tests for rl/adam: hand-computed steps, clipping modes, state.
#include "rl/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace skyisle::rl {
namespace {

TEST(Adam, MatchesHandComputedSteps) {
  // Reference values computed by hand/with double arithmetic from the Kingma & Ba
  // update with lr 0.1, betas (0.9, 0.999), eps 1e-8 and grads 0.5, -0.2, 0.1.
  AdamConfig cfg;
  cfg.lr = 0.1f;
  cfg.clip = ClipMode::None;
  Adam opt(1, cfg);
  float p = 1.0f;
  const float grads[3] = {0.5f, -0.2f, 0.1f};
  const double expect[3] = {0.900000002, 0.8654394181165108, 0.8275002408356956};
  for (int t = 0; t < 3; ++t) {
    float g = grads[t];
    opt.step(&p, &g);
    EXPECT_NEAR(p, expect[t], 2e-6) << "step " << t + 1;
  }
  EXPECT_EQ(opt.t(), 3);
  EXPECT_NEAR(opt.m()[0], 0.9f * (0.9f * 0.05f - 0.02f) + 0.01f, 1e-7f);
}

TEST(Adam, ClipGradNormScalesToMaxNorm) {
  float g[2] = {3.0f, 4.0f};
  EXPECT_FLOAT_EQ(clip_grad_norm(g, 2, 0.5f), 5.0f);
  EXPECT_FLOAT_EQ(g[0], 0.3f);
  EXPECT_FLOAT_EQ(g[1], 0.4f);
  float small[2] = {0.1f, 0.2f};
  clip_grad_norm(small, 2, 0.5f);
  EXPECT_FLOAT_EQ(small[0], 0.1f);
  EXPECT_FLOAT_EQ(small[1], 0.2f);
}

TEST(Adam, GlobalClipBeforeUpdateChangesFirstMoment) {
  AdamConfig cfg;
  cfg.clip = ClipMode::GlobalNorm;
  cfg.clip_norm = 0.5f;
  Adam opt(2, cfg);
  float p[2] = {0, 0};
  float g[2] = {3.0f, 4.0f};
  EXPECT_FLOAT_EQ(opt.step(p, g), 5.0f);
  EXPECT_NEAR(opt.m()[0], 0.1f * 0.3f, 1e-7f);
  EXPECT_NEAR(opt.m()[1], 0.1f * 0.4f, 1e-7f);
}

TEST(Adam, PerTensorClipClipsEachSegment) {
  AdamConfig cfg;
  cfg.clip = ClipMode::PerTensor;
  cfg.clip_norm = 1.0f;
  Adam opt(4, cfg);
  EXPECT_THROW(opt.set_segments({1, 2}), std::invalid_argument);
  opt.set_segments({2, 2});
  float p[4] = {0, 0, 0, 0};
  float g[4] = {3.0f, 4.0f, 0.3f, 0.4f};
  opt.step(p, g);
  EXPECT_FLOAT_EQ(g[0], 0.6f);
  EXPECT_FLOAT_EQ(g[1], 0.8f);
  EXPECT_FLOAT_EQ(g[2], 0.3f);  // norm 0.5 < 1: untouched
  EXPECT_FLOAT_EQ(g[3], 0.4f);
}

TEST(Adam, MinimisesAQuadratic) {
  AdamConfig cfg;
  cfg.lr = 0.05f;
  cfg.clip = ClipMode::None;
  Adam opt(3, cfg);
  std::vector<float> p = {2.0f, -3.0f, 0.5f}, target = {0.5f, 1.0f, -1.0f}, g(3);
  for (int it = 0; it < 2000; ++it) {
    for (int i = 0; i < 3; ++i) g[i] = 2.0f * (p[i] - target[i]);
    opt.step(p.data(), g.data());
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], target[i], 1e-2f);
}

TEST(Adam, ResetClearsState) {
  Adam opt(2, AdamConfig{});
  float p[2] = {1, 1}, g[2] = {0.1f, 0.2f};
  opt.step(p, g);
  opt.reset();
  EXPECT_EQ(opt.t(), 0);
  EXPECT_EQ(opt.m()[1], 0.0f);
  EXPECT_EQ(opt.v()[0], 0.0f);
}

}  // namespace
}  // namespace skyisle::rl
