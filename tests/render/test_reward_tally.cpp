// tests/render/test_reward_tally.cpp — the HUD's "reward" (the reward table's
// part) recomputed from a recording with shaping equals what the same battle
// records when the scenario has no shaping: rule policies do not read rewards,
// so both runs fly the same trajectory.
#include <gtest/gtest.h>

#include <filesystem>

#include "render/reward_tally.h"
#include "sim/world/arena.h"
#include "sim/policy/policy.h"
#include "sim/recording/recording.h"

namespace skyisle::render {
namespace {

// Rule vs rule on the 5v5 shipped file for `steps` steps; returns the recording.
sim::Recording record(const sim::Scenario& s, const std::string& path) {
  sim::Arena arena(s);
  arena.reset(11);
  auto red = sim::make_policy("rule"), blue = sim::make_policy("rule");
  red->reset(arena, 0, 5);
  blue->reset(arena, 1, 6);
  std::vector<sim::UavAction> a(size_t(arena.num_uavs()));
  std::span<sim::UavAction> all(a);
  sim::RecordingWriter w;
  w.open(path, arena, "rule", "rule");
  while (!arena.state().done()) {
    red->act(arena, 0, all.first(size_t(arena.team_size(0))));
    blue->act(arena, 1, all.subspan(size_t(arena.team_size(0))));
    arena.step(a);
    w.add_step(arena, a);
  }
  w.finish(arena);
  return sim::read_recording(path);
}

void tally(const sim::Recording& r, RewardTally& t, int upto) {
  for (int i = 0; i <= upto; ++i) {
    const auto& f = r.frames[size_t(i)];
    t.add(f.step, f.uavs, f.capture_holder, f.capture_progress, f.rewards,
          i + 1 == int(r.frames.size()) && r.terminated);
  }
  ASSERT_TRUE(t.covers(r.frames[size_t(upto)].step));
}

TEST(RewardTally, UnshapedIsTheRewardOfTheSameBattleWithoutShaping) {
  sim::ScenarioLoad l = sim::load_scenario_file(std::string(SKYISLE_SCENARIO_DIR) + "/5v5_rectangle.json");
  ASSERT_TRUE(l.scenario);
  sim::Scenario shaped = *l.scenario;
  shaped.max_steps = 400;
  ASSERT_EQ(shaped.rewards.profile, sim::RewardProfile::Mission);
  sim::Scenario plain = shaped;
  plain.rewards.approach = plain.rewards.hold = 0;  // the table alone
  const std::string dir = std::string(SKYISLE_TEST_OUTPUT) + "/reward_tally";
  std::filesystem::create_directories(dir);
  const sim::Recording a = record(shaped, dir + "/shaped.skyrep"), b = record(plain, dir + "/plain.skyrep");
  ASSERT_EQ(a.frames.size(), b.frames.size());
  RewardTally ta(a.header.scenario), tb(b.header.scenario);
  double shaping_seen = 0;
  const int n = int(a.frames.size());
  ASSERT_GT(n, 3);
  for (int i : {1, n / 3, n / 2, n - 1}) {
    ta = RewardTally(a.header.scenario);
    tb = RewardTally(b.header.scenario);
    tally(a, ta, i);
    tally(b, tb, i);
    for (int t = 0; t < 2; ++t) {
      EXPECT_NEAR(tb.recorded(t), tb.unshaped(t), 1e-9) << "no shaping: nothing to take out";
      EXPECT_NEAR(ta.unshaped(t), tb.recorded(t), 1e-3) << "frame " << i << " side " << t;
      shaping_seen += std::fabs(ta.recorded(t) - ta.unshaped(t));
    }
  }
  EXPECT_GT(shaping_seen, 1.0) << "the shaped run's rewards carry shaping";
}

// A state that does not follow the last one (a seek) stops the tally until step 0.
TEST(RewardTally, ASeekStopsTheTallyUntilStepZero) {
  sim::Scenario s = sim::one_island_scenario("tally", 1);
  std::vector<sim::UavState> uavs(2);
  uavs[1].team = 1;
  uavs[0].alive = uavs[1].alive = true;
  const float r[2] = {1.0f, 2.0f};
  RewardTally t(s);
  EXPECT_FALSE(t.covers(0));
  t.add(0, uavs, -1, 0, {}, false);
  t.add(1, uavs, -1, 0, r, false);
  EXPECT_TRUE(t.covers(1));
  EXPECT_DOUBLE_EQ(t.recorded(0), 1.0);
  EXPECT_DOUBLE_EQ(t.recorded(1), 2.0);
  t.add(1, uavs, -1, 0, r, false);  // the same state again: nothing added
  EXPECT_DOUBLE_EQ(t.recorded(0), 1.0);
  t.add(7, uavs, -1, 0, r, false);  // a jump
  EXPECT_FALSE(t.covers(7));
  t.add(8, uavs, -1, 0, r, false);
  EXPECT_FALSE(t.covers(8));
  t.add(0, uavs, -1, 0, {}, false);
  EXPECT_TRUE(t.covers(0));
  EXPECT_DOUBLE_EQ(t.recorded(0), 0.0);
}

}  // namespace
}  // namespace skyisle::render
