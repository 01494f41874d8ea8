// Tests for rl/nstep: hand-computed n-step targets, terminal cut, truncation.
#include "rl/nstep.h"

#include <gtest/gtest.h>

#include <vector>

namespace skyisle::rl {
namespace {

// Two agents; rewards per step {a0, a1}.
const float kR[4][2] = {{1.0f, 3.0f}, {2.0f, 0.0f}, {-1.0f, 5.0f}, {10.0f, 10.0f}};

TEST(NStep, FullWindowBootstraps) {
  NStepStep w[3] = {{kR[0]}, {kR[1]}, {kR[2]}};
  float R[2], team;
  const NStepResult r = nstep_returns(w, 3, 2, 0.9f, R, &team);
  EXPECT_EQ(r.steps, 3);
  EXPECT_TRUE(r.bootstrap);
  EXPECT_NEAR(r.discount, 0.729f, 1e-6f);
  EXPECT_NEAR(R[0], 1.0f + 0.9f * 2.0f + 0.81f * -1.0f, 1e-6f);  // 1.99
  EXPECT_NEAR(R[1], 3.0f + 0.0f + 0.81f * 5.0f, 1e-6f);          // 7.05
  EXPECT_NEAR(team, 2.0f + 0.9f * 1.0f + 0.81f * 2.0f, 1e-6f);   // 4.52
}

TEST(NStep, TerminalInsideWindowCutsAndDoesNotBootstrap) {
  NStepStep w[3] = {{kR[0]}, {kR[1], true, false}, {kR[2]}};
  float R[2], team;
  const NStepResult r = nstep_returns(w, 3, 2, 0.9f, R, &team);
  EXPECT_EQ(r.steps, 2);
  EXPECT_FALSE(r.bootstrap);
  EXPECT_EQ(r.discount, 0.0f);
  EXPECT_NEAR(R[0], 2.8f, 1e-6f);
  EXPECT_NEAR(R[1], 3.0f, 1e-6f);
  EXPECT_NEAR(team, 2.0f + 0.9f, 1e-6f);
}

TEST(NStep, TruncationBootstrapsWithGammaToTheM) {
  NStepStep w[2] = {{kR[0]}, {kR[1], false, true}};
  float R[2], team;
  const NStepResult r = nstep_returns(w, 3, 2, 0.9f, R, &team);
  EXPECT_EQ(r.steps, 2);
  EXPECT_TRUE(r.bootstrap);
  EXPECT_NEAR(r.discount, 0.81f, 1e-6f);
  EXPECT_NEAR(R[0], 2.8f, 1e-6f);
}

TEST(NStep, TerminalOnFirstStepAndOneStepTD) {
  NStepStep w[1] = {{kR[3], true, false}};
  float R[2];
  NStepResult r = nstep_returns(w, 3, 2, 0.95f, R, nullptr);
  EXPECT_EQ(r.steps, 1);
  EXPECT_EQ(r.discount, 0.0f);
  EXPECT_EQ(R[1], 10.0f);
  NStepStep w1[2] = {{kR[0]}, {kR[1]}};
  r = nstep_returns(w1, 1, 2, 0.95f, R, nullptr);  // n = 1 reads only step 0
  EXPECT_EQ(r.steps, 1);
  EXPECT_NEAR(r.discount, 0.95f, 1e-7f);
  EXPECT_EQ(R[0], 1.0f);
}

TEST(NStep, IncompleteWindowThrows) {
  NStepStep w[2] = {{kR[0]}, {kR[1]}};
  EXPECT_THROW(nstep_returns(w, 3, 2, 0.9f, nullptr, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace skyisle::rl
