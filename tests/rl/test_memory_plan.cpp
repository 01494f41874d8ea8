// tests/rl/test_memory_plan.cpp — rl/memory_plan.h: the automatic buffer size and
// the refusal of a run that would not fit.
#include <gtest/gtest.h>

#include "rl/memory_plan.h"
#include "sim/world/arena.h"
#include "sim/scenario/scenario.h"
#include "tests/rl/rl_test_files.h"

namespace skyisle::rl {
namespace {
sim::Scenario five_v_five() { return test::shipped_scenario("5v5_rectangle.json"); }

TEST(TrainerMemoryPlan, AutomaticBufferIsThePapersUpToTwoGiB) {
  const sim::Scenario s = five_v_five();
  sim::Arena arena(s);
  const TeamSpec spec = make_team_spec(arena, 0);
  EXPECT_EQ(auto_buffer_slots(spec.agents, true), 500000);  // paper Table 2
  // A huge critic-only block makes slots big: fewer fit.
  EXPECT_LT(auto_buffer_slots(spec.agents, true, 1e6), 500000);
  TrainConfig c;
  c.buffer_size = 0;
  resolve_buffer_size(c, arena, "");
  EXPECT_EQ(c.buffer_size, 500000);
  c.buffer_size = 123;
  resolve_buffer_size(c, arena, "");
  EXPECT_EQ(c.buffer_size, 123);  // set by the user: kept
}

TEST(TrainerMemoryPlan, RefusesARunOverTheLimit) {
  const sim::Scenario s = five_v_five();
  sim::Arena arena(s);
  TrainConfig c;
  c.buffer_size = 1000;
  c.max_memory_gb = 100;
  EXPECT_EQ(check_memory(c, arena, "").rfind("memory: about", 0), 0u);
  c.max_memory_gb = 1e-6;
  try {
    check_memory(c, arena, "");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("buffer_size=1000"), std::string::npos) << e.what();
  }
  // A co-trained blue adds its own side.
  TrainConfig b = c;
  b.max_memory_gb = 0;
  const MemoryEstimate red = estimate_side(make_team_spec(arena, 0), b, b.uses_per());
  EXPECT_GT(red.buffer, 0);
  EXPECT_GT(red.nets, 0);
  EXPECT_GT(red.batch, 0);
}

}  // namespace
}  // namespace skyisle::rl
