// tests/sim/test_capture.cpp — capture progress, freeze while contested, decay,
// flip, and capture ending the episode (sim/world/capture.h).
#include <gtest/gtest.h>

#include "sim/world/capture.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

using testing::count_events;
using testing::duel_scenario;
using testing::idle_actions;
using testing::park_all;

TEST(Capture, ProgressAfterKHeldSteps) {
  CaptureTracker c;
  c.reset(200, 400);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(c.update(1, 0), -1);
  EXPECT_EQ(c.holder(), 0);
  EXPECT_DOUBLE_EQ(c.progress(), 0.25);
  for (int i = 0; i < 10; ++i) c.update(1, 1);  // contested: frozen
  EXPECT_TRUE(c.contested());
  EXPECT_DOUBLE_EQ(c.progress(), 0.25);
  for (int i = 0; i < 40; ++i) c.update(0, 0);  // nobody: decays 1/400 per step
  EXPECT_DOUBLE_EQ(c.progress(), 0.25 - 40.0 / 400.0);
  for (int i = 0; i < 200; ++i) c.update(0, 0);
  EXPECT_DOUBLE_EQ(c.progress(), 0.0);
  EXPECT_EQ(c.holder(), -1);
}

TEST(Capture, RivalProgressDecaysFirstThenFlips) {
  CaptureTracker c;
  c.reset(200, 400);
  for (int i = 0; i < 20; ++i) c.update(2, 0);  // red 0.10
  for (int i = 0; i < 19; ++i) c.update(0, 1);  // blue undoes red's work
  EXPECT_EQ(c.holder(), 0);
  EXPECT_DOUBLE_EQ(c.progress(), 0.005);
  c.update(0, 1);
  EXPECT_DOUBLE_EQ(c.progress(), 0.0);
  EXPECT_EQ(c.holder(), 1);
  for (int i = 0; i < 10; ++i) c.update(0, 1);
  EXPECT_EQ(c.holder(), 1);
  EXPECT_DOUBLE_EQ(c.progress(), 0.05);
}

TEST(Capture, FullProgressCapturesExactlyAtCaptureSteps) {
  CaptureTracker c;
  c.reset(200, 400);
  for (int i = 0; i < 199; ++i) ASSERT_EQ(c.update(0, 3), -1);
  EXPECT_EQ(c.update(0, 3), 1);
  EXPECT_EQ(c.captured_by(), 1);
  EXPECT_DOUBLE_EQ(c.progress(), 1.0);
}

TEST(Capture, ArenaCaptureTerminatesWithWinnerAndRewards) {
  Scenario s = duel_scenario();
  s.capture.capture_steps = 20;
  Arena a(s);
  a.reset(1);
  park_all(a);
  auto acts = idle_actions(a);
  for (int i = 0; i < 10; ++i) {
    a.place_uav(0, 1, {400, 250}, 0.0, 2.0);  // red recon at the island centre
    a.step(acts);
  }
  EXPECT_EQ(a.state().capture_holder, 0);
  EXPECT_FLOAT_EQ(a.state().capture_progress, 0.5f);
  // The enemy arrives: contested, frozen.
  a.place_uav(1, 1, {420, 260}, kPi, 2.0);
  a.place_uav(0, 1, {400, 250}, 0.0, 2.0);
  a.step(acts);
  EXPECT_TRUE(a.state().contested);
  EXPECT_FLOAT_EQ(a.state().capture_progress, 0.5f);
  a.place_uav(1, 1, {40, 480}, kPi, 2.0);  // leaves again
  for (int i = 0; i < 10 && !a.state().done(); ++i) {
    a.place_uav(0, 1, {400, 250}, 0.0, 2.0);
    a.step(acts);
  }
  const WorldState& ws = a.state();
  EXPECT_TRUE(ws.terminated);
  EXPECT_FALSE(ws.truncated);
  EXPECT_EQ(ws.end_reason, EndReason::Capture);
  EXPECT_EQ(ws.captured_by, 0);
  EXPECT_EQ(ws.winner, 0);
  EXPECT_EQ(count_events(ws, EventType::Captured), 1);
  // Each alive red unit: +capture 14 + survive 14 on the final step.
  EXPECT_FLOAT_EQ(ws.reward[0], 28.0f);
  EXPECT_FLOAT_EQ(ws.reward[size_t(ws.slot(1, 0))], 14.0f);  // blue: survive only
  EXPECT_TRUE(a.metrics(0).captured);
  EXPECT_EQ(a.metrics(0).outcome, Outcome::Win);
  EXPECT_EQ(a.metrics(1).outcome, Outcome::Loss);
}

TEST(Capture, NoObjectiveMeansNoCapture) {
  Scenario s = duel_scenario();
  s.islands[0].objective = false;
  Arena a(s);
  a.reset(1);
  auto acts = idle_actions(a);
  for (int i = 0; i < 30; ++i) {
    a.place_uav(0, 1, {400, 250}, 0.0, 2.0);
    a.step(acts);
  }
  EXPECT_EQ(a.state().capture_holder, -1);
  EXPECT_FLOAT_EQ(a.state().capture_progress, 0.0f);
}

}  // namespace
}  // namespace skyisle::sim
