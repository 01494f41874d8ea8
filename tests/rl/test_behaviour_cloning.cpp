// tests/rl/test_behaviour_cloning.cpp — BC on rule-expert demonstrations lowers
// the supervised loss and raises the discrete-head imitation accuracy.
#include <gtest/gtest.h>

#include <cstring>

#include "rl/actor_policy.h"
#include "rl/behaviour_cloning.h"
#include "sim/world/arena.h"
#include "sim/policy/policy.h"

namespace skyisle::rl {
namespace {

// Six rule-expert missions at 5 v 5 (at most 300 steps each), seed 3.
Demonstrations rule_demonstrations() {
  auto l = sim::load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/5v5_rectangle.json");
  EXPECT_TRUE(l.scenario);
  sim::Scenario s = *l.scenario;
  s.max_steps = 300;
  auto expert = sim::make_policy("rule");
  auto blue = sim::make_policy("rule");
  DemoOptions opt;
  opt.episodes = 6;
  opt.seed = 3;
  return collect_demonstrations(s, *expert, *blue, opt);
}

TEST(BehaviourCloning, ImitatesTheRuleExpert) {
  Demonstrations d = rule_demonstrations();
  ASSERT_EQ(d.episodes_run, 6);
  ASSERT_EQ(d.episodes_kept, 6);
  ASSERT_GT(d.samples(0), 50u);

  MaddpgConfig mc;
  mc.max_batch = 128;
  mc.seed = 4;
  Maddpg m(d.spec.agents, mc, nullptr);
  BcOptions bo;
  bo.epochs = 40;
  bo.batch = 128;
  bo.lr = 3e-3f;
  BcReport r = behaviour_clone(m, d, bo);
  ASSERT_EQ(r.epoch_loss.size(), 40u);
  EXPECT_LT(r.epoch_loss.back(), 0.5 * r.epoch_loss.front())
      << r.epoch_loss.front() << " -> " << r.epoch_loss.back();
  EXPECT_GT(r.accuracy_after, r.accuracy_before + 0.2)
      << r.accuracy_before << " -> " << r.accuracy_after;
  EXPECT_GT(r.accuracy_after, 0.7);
  EXPECT_LT(r.mse_after, r.mse_before);
  // Targets follow the actors (BC is the starting point of RL).
  for (int i = 0; i < m.num_agents(); ++i)
    EXPECT_EQ(0, std::memcmp(m.nets(i).actor->params(), m.nets(i).target_actor->params(),
                             m.nets(i).actor->num_params() * sizeof(float)));
}

// Entity networks clone per unit type: one actor per type learns from all its
// units' samples, and every unit of the type ends with those tensors.
TEST(BehaviourCloning, EntityNetworksCloneOneActorPerType) {
  Demonstrations d = rule_demonstrations();
  MaddpgConfig mc;
  mc.arch = Architecture::Entity;
  mc.max_batch = 128;
  mc.seed = 4;
  Maddpg m(d.spec.agents, mc, nullptr, make_entity_team(d.spec));
  BcOptions bo;
  bo.epochs = 30;
  bo.batch = 128;
  bo.lr = 3e-3f;
  BcReport r = behaviour_clone(m, d, bo);
  EXPECT_LT(r.epoch_loss.back(), 0.5 * r.epoch_loss.front()) << r.epoch_loss.front() << " -> " << r.epoch_loss.back();
  EXPECT_GT(r.accuracy_after, r.accuracy_before + 0.2) << r.accuracy_before << " -> " << r.accuracy_after;
  EXPECT_LT(r.mse_after, r.mse_before);
  for (int i = 0; i < m.num_agents(); ++i) {
    const int rep = m.type_group(i).front();
    const size_t P = m.nets(i).actor->num_params();
    EXPECT_EQ(0, std::memcmp(m.nets(i).actor->params(), m.nets(rep).actor->params(), P * sizeof(float))) << i;
    EXPECT_EQ(0, std::memcmp(m.nets(i).target_actor->params(), m.nets(rep).actor->params(), P * sizeof(float))) << i;
  }
}

TEST(BehaviourCloning, SuccessThresholdDropsBadEpisodes) {
  auto l = sim::load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/5v5_rectangle.json");
  ASSERT_TRUE(l.scenario);
  sim::Scenario s = *l.scenario;
  s.max_steps = 200;
  auto idle = sim::make_policy("idle");  // an idle red side loses units: low success
  auto blue = sim::make_policy("rule");
  DemoOptions opt;
  opt.episodes = 4;
  opt.min_success = 1.01;  // unreachable: nothing is kept
  Demonstrations d = collect_demonstrations(s, *idle, *blue, opt);
  EXPECT_EQ(d.episodes_run, 4);
  EXPECT_EQ(d.episodes_kept, 0);
  EXPECT_EQ(d.samples(0), 0u);
}

}  // namespace
}  // namespace skyisle::rl
