// tests/rl/test_mappo_learner.cpp — MAPPO behind the Learner interface
// (rl/mappo_learner.h) in tiny training runs on the 5v5 scenario: it trains
// (updates, moving actors and log-std), the same seed gives the same run for 1,
// 2 and 3 threads, a resume is bit-exact, the checkpoint flies through
// load_policy, the config refuses what MAPPO cannot do, and init_from starts a
// 7v7 run from a 5v5 run's networks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "rl/checkpoint.h"
#include "rl/mappo_learner.h"
#include "rl/opponents.h"
#include "rl/ppo_loss.h"
#include "rl/rollout.h"
#include "rl/safetensors.h"
#include "rl/trainer.h"
#include "sim/scenario/scenario.h"
#include "sim/world/vec_env.h"
#include "tests/rl/rl_test_files.h"

namespace skyisle::rl {
namespace {
namespace fs = std::filesystem;
sim::Scenario load(const std::string& name) { return test::shipped_scenario(name); }
fs::path fresh_dir(const std::string& name) { return test::fresh_dir("skyisle_mappo_test", name); }
using test::metrics_without_wall;

TrainConfig tiny_mappo() {
  TrainConfig c;
  c.algo = Algorithm::Mappo;
  c.arch = Architecture::Entity;
  c.bc_episodes = 0;
  c.episodes = 6;
  c.max_steps = 80;
  c.envs = 2;
  c.threads = 2;
  c.batch_size = 64;
  c.ppo_epochs = 2;
  c.ppo_minibatches = 2;
  c.checkpoint_every = 2;
  return c;
}

bool same_actors(const fs::path& a, const fs::path& b) {
  LoadedPolicy pa = load_policy(a.string()), pb = load_policy(b.string());
  for (int i = 0; i < pa.nets->num_agents(); ++i) {
    const Network& x = *pa.nets->nets(i).actor;
    const Network& y = *pb.nets->nets(i).actor;
    if (x.num_params() != y.num_params() || std::memcmp(x.params(), y.params(), x.num_params() * sizeof(float)))
      return false;
  }
  return true;
}

// One training round of the learner against the rule expert: every env flies
// one episode, then end_round's update.
void play_one_round(sim::VecEnv& envs, WorkerPool& pool, MappoLearner& l, const TrainConfig& c) {
  Rollout ro(envs, RolloutTasks{&pool, false});
  Learner* ls[] = {&l};
  ScriptedOpponent blue("rule", "", c.envs);
  RunCounters counters;
  l.begin_round(0);
  ro.run_round(c.envs, 0, c.seed, ls, &blue, counters);
}

TEST(Mappo, TrainsAndFliesThroughLoadPolicy) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("trains");
  TrainSummary sum = Trainer(s, tiny_mappo(), d).run(false);
  EXPECT_EQ(sum.episodes, 6);
  // 3 rounds x 2 epochs x 2 minibatches.
  EXPECT_EQ(sum.updates, 12);
  LoadedPolicy p = load_policy(d.string());
  EXPECT_TRUE(p.nets->entity());
  EXPECT_EQ(p.nets->updates(), 12);
  // The learned log-std moved from its initial value and is in the checkpoint.
  SafetensorsFile f = SafetensorsFile::read(resolve_checkpoint_path(d.string()));
  float ls[2];
  f.read_f32("red.mappo.type0.log_std", {2}, ls);
  EXPECT_NE(ls[0], -0.5f);
  double vn[3];
  f.read_f64("red.mappo.value_norm", {3}, vn);
  EXPECT_GT(vn[0], 0.0);  // the value normaliser saw the targets
}

TEST(Mappo, SameSeedSameRunForOneAndTwoThreads) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b"), c = fresh_dir("det_c"), d = fresh_dir("det_d");
  TrainConfig one = tiny_mappo(), three = tiny_mappo();
  one.threads = 1;
  three.threads = 3;  // more workers than unit types: the update's tasks dealt another way
  Trainer(s, tiny_mappo(), a).run(false);
  Trainer(s, tiny_mappo(), b).run(false);
  Trainer(s, one, c).run(false);
  Trainer(s, three, d).run(false);
  EXPECT_EQ(metrics_without_wall(a), metrics_without_wall(b));
  EXPECT_EQ(metrics_without_wall(a), metrics_without_wall(c));
  EXPECT_EQ(metrics_without_wall(a), metrics_without_wall(d));
  EXPECT_TRUE(same_actors(a, b));
  EXPECT_TRUE(same_actors(a, c));
  EXPECT_TRUE(same_actors(a, d));
}

TEST(Mappo, ResumeIsBitExact) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path full = fresh_dir("resume_full"), cut = fresh_dir("resume_cut");
  Trainer(s, tiny_mappo(), full).run(false);
  {
    Trainer t(s, tiny_mappo(), cut);
    t.stop_after(2);
    t.run(false);
  }
  TrainSummary sum = Trainer(s, tiny_mappo(), cut).run(true);
  EXPECT_TRUE(sum.resumed);
  EXPECT_TRUE(sum.bit_exact_resume);
  EXPECT_EQ(metrics_without_wall(full), metrics_without_wall(cut));
  EXPECT_TRUE(same_actors(full, cut));
}

// The learner's storage wired into GAE: the value stored for step t is V_i of
// step t's observations (the networks stay put at ppo_lr = 1e-20), and with
// lambda = 0 (the value normaliser still the identity in the first round) the
// target of step t is its own reward plus gamma times the value stored at step
// t + 1; a terminated episode's last target is its reward alone. Fails if values
// or targets are stored or read one step off.
TEST(Mappo, ValueTargetsWireToTheirOwnSteps) {
  sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny_mappo();
  c.ppo_gae_lambda = 0;
  c.ppo_lr = 1e-20;
  c.max_steps = 400;
  c.envs = 6;  // enough episodes that some red unit dies (checked below)
  s.max_steps = c.max_steps;
  WorkerPool pool(1);
  sim::VecEnv envs(s, c.envs, c.seed, pool, sim::VecEnvOptions{sim::Episodes::ByCaller, 1});
  MappoLearner l(c, 0, 101, envs.arena(0), &pool);
  play_one_round(envs, pool, l, c);
  EXPECT_GT(l.updates(), 0);
  int checked = 0, nonzero = 0;
  int shorter = 0;
  for (int k = 0; k < c.envs; ++k) {
    ASSERT_GT(l.stored_steps(k), 1);
    for (int i = 0; i < 5; ++i) {
      // A unit's stream ends where it is first dead (death masking), else with the episode.
      const int len = l.stream_steps(k, i);
      ASSERT_LE(len, l.stored_steps(k));
      shorter += len < l.stored_steps(k);
      // Death masking: the stream stops at the first step whose own alive flag is 0.
      const int alive_at = l.nets().obs_offset(i) + l.spec().slots[size_t(i)].own;
      for (int t = 0; t < len; ++t) {
        ASSERT_EQ(l.stored_obs(t, k)[alive_at], 1.0f) << "agent " << i << " step " << t;
      }
      if (len < l.stored_steps(k)) {
        EXPECT_EQ(l.stored_obs(len, k)[alive_at], 0.0f);
      }
      for (int t = 0; t + 1 < len; ++t) {
        const double want = l.stored_reward(t, k, i) + c.gamma * l.stored_value(t + 1, k, i);
        ASSERT_NEAR(l.stored_target(t, k, i), want, 1e-4 * (1 + std::abs(want)))
            << "env " << k << " agent " << i << " step " << t;
        ++checked;
        nonzero += l.stored_reward(t, k, i) != 0.0f;
      }
      if (len > 0 && len < c.max_steps) {
        EXPECT_NEAR(l.stored_target(len - 1, k, i), l.stored_reward(len - 1, k, i), 1e-5);
      }
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(nonzero, 0);
  EXPECT_GT(shorter, 0) << "no unit died: the death-masking checks did not run";
  std::vector<float> row(size_t(l.nets().critic_input()), 0.0f);
  for (int k = 0; k < c.envs; ++k)
    for (int t : {0, 1, 7, l.stored_steps(k) - 1}) {
      std::copy_n(l.stored_obs(t, k), l.nets().total_obs(), row.data());
      for (int i = 0; i < 5; ++i)
        EXPECT_NEAR(l.nets().nets(i).critic->forward(row.data(), 1)[0], l.stored_value(t, k, i), 1e-5)
            << "env " << k << " agent " << i << " step " << t;
    }
}

// A type's value network takes its Adam step on the sum of its agents'
// gradients (each agent's value network object holds its part, and they are
// computed as tasks of their own). With one epoch of one minibatch, Adam's first
// step moves each parameter by about lr against the sign of that sum, so the
// step's signs are checked against the gradients recomputed here from the
// stored rows, agent by agent, at the parameters before the round. Fails if the
// step took the first agent's part alone, or another agent's rows or targets.
TEST(Mappo, TypeValueNetworkStepsOnTheSumOfItsAgentsGradients) {
  sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny_mappo();
  c.ppo_epochs = 1;
  c.ppo_minibatches = 1;
  s.max_steps = c.max_steps;
  WorkerPool pool(2);
  sim::VecEnv envs(s, c.envs, c.seed, pool, sim::VecEnvOptions{sim::Episodes::ByCaller, 1});
  MappoLearner l(c, 0, 101, envs.arena(0), &pool);
  const std::vector<int> grp = l.nets().network_groups()[0];
  ASSERT_GT(grp.size(), 1u);
  const int rep = grp.front();
  const size_t P = l.nets().nets(rep).critic->num_params();
  const float* p0 = l.nets().nets(rep).critic->params();
  const std::vector<float> before(p0, p0 + P);
  play_one_round(envs, pool, l, c);
  ASSERT_EQ(l.updates(), 1);
  const float* p1 = l.nets().nets(rep).critic->params();
  const std::vector<float> after(p1, p1 + P);

  PpoLossConfig lc;
  lc.value_clip = float(c.ppo_value_clip);
  lc.value_coef = float(c.ppo_value_coef);
  const int D = l.nets().critic_input(), RO = l.nets().total_obs();
  std::vector<double> sum(P, 0.0), first(P, 0.0);
  for (int i : grp) {
    Network& net = *l.nets().nets(i).critic;
    std::copy(before.begin(), before.end(), net.params());
    net.zero_grad();
    std::vector<float> rows, vold, target;
    for (int k = 0; k < c.envs; ++k)
      for (int t = 0; t < l.stream_steps(k, i); ++t) {
        rows.insert(rows.end(), l.stored_obs(t, k), l.stored_obs(t, k) + RO);
        rows.resize(rows.size() + size_t(D - RO), 0.0f);  // V(s) reads no action
        vold.push_back(l.stored_value(t, k, i));
        target.push_back(l.value_normaliser().normalise(l.stored_target(t, k, i)));
      }
    const int n = int(vold.size());
    ASSERT_GT(n, 0);
    std::vector<float> dv(size_t(net.max_batch()));
    for (int r0 = 0; r0 < n; r0 += net.max_batch()) {
      const int b = std::min(net.max_batch(), n - r0);
      const float* v = net.forward(rows.data() + size_t(r0) * size_t(D), b);
      ppo_value_loss(lc, b, v, vold.data() + r0, target.data() + r0, 1.0f, dv.data(), nullptr);
      net.backward(dv.data(), b, true, false);
    }
    for (size_t p = 0; p < P; ++p) {
      sum[p] += net.grads()[p];
      if (i == rep) first[p] = net.grads()[p];
    }
  }
  double big = 0;
  for (double g : sum) big = std::max(big, std::abs(g));
  ASSERT_GT(big, 0.0);
  const double lr = c.ppo_lr;
  int decisive = 0, agree = 0, first_differs = 0;
  for (size_t p = 0; p < P; ++p) {
    // Gradients well above Adam's eps and float rounding: the step is lr x sign.
    if (std::abs(sum[p]) < 1e-3 * big) continue;
    ++decisive;
    const double step = double(before[p]) - double(after[p]);
    agree += step * sum[p] > 0 && std::abs(step) > 0.5 * lr;
    first_differs += first[p] * sum[p] < 0 && std::abs(first[p]) > 1e-3 * big;
  }
  EXPECT_GT(decisive, 100);
  EXPECT_EQ(agree, decisive);
  // The check tells the sum from the first agent's part alone.
  EXPECT_GT(first_differs, 0);
}

TEST(Mappo, ConfigRefusesWhatMappoCannotDo) {
  TrainConfig c = tiny_mappo();
  c.arch = Architecture::Paper;
  try {
    validate_config(c);
    FAIL() << "arch=paper accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'algo'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("arch=entity"), std::string::npos) << e.what();
  }
  c = tiny_mappo();
  c.bc_episodes = 8;  // variant rainbow's warm start
  EXPECT_THROW(validate_config(c), ConfigError);
  c = tiny_mappo();
  c.blue = "maddpg";
  EXPECT_THROW(validate_config(c), ConfigError);
  EXPECT_NO_THROW(validate_config(tiny_mappo()));
}

// init_from: a 7v7 run starts from a 5v5 run's per-type networks (actors, value
// networks, log-std, value normaliser). At ppo_lr = 1e-20 nothing moves during
// the new run (by more than 1e-20), so its checkpoint holds the source's tensors; a run
// that ignored init_from would hold its own random ones.
TEST(Mappo, InitFromStartsFromAnotherTeamSizesRun) {
  fs::path src = fresh_dir("init_src"), dst = fresh_dir("init_dst");
  Trainer(load("5v5_rectangle.json"), tiny_mappo(), src).run(false);
  TrainConfig c = tiny_mappo();
  c.episodes = 2;
  c.ppo_lr = 1e-20;
  c.init_from = src.string();
  Trainer(load("7v7_rectangle.json"), c, dst).run(false);
  LoadedPolicy a = load_policy(src.string()), b = load_policy(dst.string());
  ASSERT_EQ(b.nets->num_agents(), 7);
  for (int i = 0; i < 7; ++i) {
    int j = 0;
    while (a.spec.types[size_t(j)] != b.spec.types[size_t(i)]) ++j;
    for (auto part : {&AgentNets::actor, &AgentNets::critic}) {
      const Network& x = *(a.nets->nets(j).*part);
      const Network& y = *(b.nets->nets(i).*part);
      ASSERT_EQ(x.num_params(), y.num_params());
      float most = 0;  // lr 1e-20 still moves parameters near 0 by about 1e-20
      for (size_t q = 0; q < x.num_params(); ++q) most = std::max(most, std::fabs(x.params()[q] - y.params()[q]));
      EXPECT_LT(most, 1e-12f) << "agent " << i << (part == &AgentNets::actor ? " actor" : " critic");
    }
  }
  SafetensorsFile fa = SafetensorsFile::read(resolve_checkpoint_path(src.string()));
  SafetensorsFile fb = SafetensorsFile::read(resolve_checkpoint_path(dst.string()));
  float la[2], lb[2];
  fa.read_f32("red.mappo.type0.log_std", {2}, la);
  fb.read_f32("red.mappo.type0.log_std", {2}, lb);
  EXPECT_EQ(la[0], lb[0]);
  EXPECT_EQ(la[1], lb[1]);
  EXPECT_NE(lb[0], -0.5f);  // not the initial log-std
}

// A refused init_from names the key and the file, and leaves no run folder.
TEST(Mappo, InitFromRefusesWhatItCannotRead) {
  const sim::Scenario s = load("7v7_rectangle.json");
  fs::path dst = fresh_dir("init_refused");
  fs::remove_all(dst);
  TrainConfig c = tiny_mappo();
  c.init_from = (dst.parent_path() / "no_such_run.safetensors").string();
  try {
    Trainer(s, c, dst).run(false);
    FAIL() << "a missing init_from accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'init_from'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_run.safetensors"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dst));
  // Per-agent (paper) networks have nothing to give entity networks.
  fs::path paper = fresh_dir("init_paper");
  TrainConfig p;
  p.variant = Variant::Maddpg;
  p.episodes = 1;
  p.max_steps = 20;
  p.warmup_steps = 1000000;
  p.buffer_size = 64;
  p.batch_size = 16;
  Trainer(load("5v5_rectangle.json"), p, paper).run(false);
  c.init_from = paper.string();
  try {
    Trainer(s, c, dst).run(false);
    FAIL() << "a paper checkpoint accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("entity networks"), std::string::npos) << e.what();
  }
}

TEST(Mappo, PpoKeysHaveNoEffectUnderMaddpg) {
  TrainConfig c;
  apply_setting(c, "ppo_clip=0.3");
  const auto w = ineffective_settings(c, {"ppo_clip"});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("ppo_clip=0.3 has no effect: PPO is off (algo=maddpg)"), std::string::npos) << w[0];
  apply_setting(c, "algo=mappo");
  EXPECT_TRUE(ineffective_settings(c, {"ppo_clip"}).empty());
  EXPECT_EQ(config_value_text(c, "algo"), "mappo");
  EXPECT_THROW(apply_setting(c, "algo=ppo"), ConfigError);
}

}  // namespace
}  // namespace skyisle::rl
