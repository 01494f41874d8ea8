// tests/sim/test_vec_env.cpp — VecEnv seeding, auto-reset and thread-count
// independence (sim/vec_env.h).
#include <gtest/gtest.h>

#include <vector>

#include "sim/vec_env.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

struct RunResult {
  std::vector<float> obs, rewards;
  std::vector<uint8_t> term, trunc;
  int episodes = 0;
};

RunResult run_envs(const Scenario& s, int envs, int threads, int steps) {
  VecEnv v(s, envs, 77, threads);
  RunResult out;
  out.obs.assign(size_t(envs) * size_t(v.obs_stride()), 0.0f);
  out.rewards.assign(size_t(envs) * size_t(v.num_uavs()), 0.0f);
  out.term.assign(size_t(envs), 0);
  out.trunc.assign(size_t(envs), 0);
  v.bind({out.obs.data(), out.rewards.data(), out.term.data(), out.trunc.data()});
  v.reset();
  Rng r(9);
  std::vector<UavAction> acts(size_t(envs) * size_t(v.num_uavs()));
  std::vector<float> all_obs;
  for (int i = 0; i < steps; ++i) {
    for (auto& a : acts) {
      a.roll_rate = r.uniform(-1.0f, 1.0f);
      a.thrust = r.uniform(-1.0f, 1.0f);
      a.radar = int16_t(r.below(11));
      a.attack = int16_t(r.below(3));
    }
    v.step(acts);
    for (int k = 0; k < envs; ++k) out.episodes += out.term[size_t(k)] | out.trunc[size_t(k)];
    all_obs.insert(all_obs.end(), out.obs.begin(), out.obs.end());
  }
  out.obs = all_obs;
  return out;
}

TEST(VecEnv, ThreadCountDoesNotChangeResults) {
  Scenario s = testing::duel_scenario(3, 1);
  s.max_steps = 60;  // several auto-resets
  const RunResult one = run_envs(s, 4, 1, 200);
  const RunResult two = run_envs(s, 4, 2, 200);
  EXPECT_EQ(one.obs, two.obs);
  EXPECT_EQ(one.rewards, two.rewards);
  EXPECT_GE(one.episodes, 12);
  EXPECT_EQ(one.episodes, two.episodes);
}

TEST(VecEnv, EnvKIsSeededFromMixSeedAndLayoutMatchesArena) {
  Scenario s = testing::duel_scenario(3, 1);
  VecEnv v(s, 3, 77, 1);
  std::vector<float> obs(size_t(3 * v.obs_stride()));
  v.bind({obs.data(), nullptr, nullptr, nullptr});
  v.reset();
  Arena ref(s);
  ref.reset(mix_seed(mix_seed(77, 2), 0));
  EXPECT_EQ(v.arena(2).episode_seed(), ref.episode_seed());
  EXPECT_EQ(v.obs_offset(0), 0);
  EXPECT_EQ(v.obs_size(0), ref.obs_size(0, 0));
  EXPECT_EQ(v.obs_offset(4), v.obs_offset(3) + v.obs_size(3));
  std::vector<float> o(size_t(ref.obs_size(1, 0)));
  ref.observe(1, 0, o.data());
  const float* got = obs.data() + 2 * v.obs_stride() + v.obs_offset(3);
  for (size_t i = 0; i < o.size(); ++i) EXPECT_FLOAT_EQ(got[i], o[i]);
}

TEST(VecEnv, AutoResetStartsTheNextEpisodeWithTheNextSeed) {
  Scenario s = testing::duel_scenario(2, 1);
  s.max_steps = 3;
  VecEnv v(s, 1, 5, 1);
  std::vector<float> obs(size_t(v.obs_stride())), rew(size_t(v.num_uavs()));
  std::vector<uint8_t> term(1), trunc(1);
  v.bind({obs.data(), rew.data(), term.data(), trunc.data()});
  v.reset();
  std::vector<UavAction> acts(size_t(v.num_uavs()));
  for (int i = 0; i < 3; ++i) v.step(acts);
  EXPECT_EQ(trunc[0], 1);
  EXPECT_EQ(term[0], 0);
  for (float r : rew) EXPECT_FLOAT_EQ(r, 14.0f);  // final rewards of the ended episode
  EXPECT_EQ(v.last_metrics(0, 0).length, 3);
  EXPECT_EQ(v.arena(0).state().step, 0);
  EXPECT_EQ(v.arena(0).episode_seed(), mix_seed(mix_seed(5, 0), 1));
}

}  // namespace
}  // namespace skyisle::sim
