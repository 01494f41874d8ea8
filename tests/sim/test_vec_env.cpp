// tests/sim/test_vec_env.cpp — VecEnv seeding, auto-reset and thread-count
// independence (sim/world/vec_env.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sim/world/vec_env.h"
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

TEST(VecEnv, ResetWithOneSeedPerEnvSeedsEachEnvsEpisodesFromItsOwn) {
  Scenario s = testing::duel_scenario(2, 1);
  s.max_steps = 3;
  VecEnv v(s, 2, 5, 1);
  EXPECT_EQ(v.env_seed(1), mix_seed(5, 1));
  const std::vector<uint64_t> seeds = {123, 456};
  v.reset(seeds);
  EXPECT_EQ(v.env_seed(0), 123u);
  EXPECT_EQ(v.arena(0).episode_seed(), mix_seed(123, 0));
  EXPECT_EQ(v.arena(1).episode_seed(), mix_seed(456, 0));
  std::vector<UavAction> acts(size_t(2 * v.num_uavs()));
  for (int i = 0; i < 3; ++i) v.step(acts);  // auto-reset: episode 1 from the same base
  EXPECT_EQ(v.arena(1).episode_seed(), mix_seed(456, 1));
  v.reset();  // a plain reset keeps the bases and restarts at episode 0
  EXPECT_EQ(v.arena(1).episode_seed(), mix_seed(456, 0));
  const std::vector<uint64_t> one = {1};
  EXPECT_THROW(v.reset(one), std::invalid_argument);
}

// run_steps (one hand-off per batch, actions chosen per env on its worker)
// gives the bytes of step() called with the same actions, for 1 and 2 threads.
TEST(VecEnv, RunStepsEqualsStepByStepForAnyThreadCount) {
  Scenario s = testing::duel_scenario(3, 1);
  s.max_steps = 50;  // auto-resets inside a batch
  const int envs = 5, steps = 130;
  auto action_of = [](int k, int i, int slot) {
    Rng r(mix_seed(mix_seed(uint64_t(k), uint64_t(i)), uint64_t(slot)));
    UavAction a;
    a.roll_rate = r.uniform(-1.0f, 1.0f);
    a.thrust = r.uniform(-1.0f, 1.0f);
    a.radar = int16_t(r.below(11));
    a.attack = int16_t(r.below(4));
    return a;
  };
  struct Out {
    std::vector<float> obs, rew;
    std::vector<double> reward_sum;
    std::vector<int> ends;
    uint64_t state = 0;
  };
  auto make = [&](VecEnv& v, Out& o, std::vector<uint8_t>& term, std::vector<uint8_t>& trunc) {
    o.obs.assign(size_t(envs) * size_t(v.obs_stride()), 0.0f);
    o.rew.assign(size_t(envs) * size_t(v.num_uavs()), 0.0f);
    o.reward_sum.assign(size_t(envs), 0.0);
    o.ends.assign(size_t(envs), 0);
    term.assign(size_t(envs), 0);
    trunc.assign(size_t(envs), 0);
    v.bind({o.obs.data(), o.rew.data(), term.data(), trunc.data()});
    v.reset();
  };
  auto finish = [&](VecEnv& v, Out& o) {
    for (int k = 0; k < envs; ++k) o.state ^= testing::state_hash(v.arena(k).state()) * uint64_t(k + 1);
  };
  // Reference: step() every step, one thread.
  Out ref;
  {
    VecEnv v(s, envs, 3, 1);
    std::vector<uint8_t> term, trunc;
    make(v, ref, term, trunc);
    std::vector<UavAction> acts(size_t(envs) * size_t(v.num_uavs()));
    for (int i = 0; i < steps; ++i) {
      for (int k = 0; k < envs; ++k)
        for (int u = 0; u < v.num_uavs(); ++u) acts[size_t(k * v.num_uavs() + u)] = action_of(k, i, u);
      v.step(acts);
      for (int k = 0; k < envs; ++k) {
        for (int u = 0; u < v.num_uavs(); ++u) ref.reward_sum[size_t(k)] += ref.rew[size_t(k * v.num_uavs() + u)];
        ref.ends[size_t(k)] += term[size_t(k)] | trunc[size_t(k)];
      }
    }
    finish(v, ref);
  }
  for (int threads : {1, 2}) {
    for (int batch : {1, 7, 130}) {
      VecEnv v(s, envs, 3, threads);
      Out o;
      std::vector<uint8_t> term, trunc;
      make(v, o, term, trunc);
      for (int done = 0; done < steps; done += batch) {
        const int b = std::min(batch, steps - done);
        v.run_steps(
            b,
            [&](int k, int i, std::span<UavAction> out) {
              for (int u = 0; u < v.num_uavs(); ++u) out[size_t(u)] = action_of(k, done + i, u);
            },
            [&](int k, int) {
              for (int u = 0; u < v.num_uavs(); ++u) o.reward_sum[size_t(k)] += o.rew[size_t(k * v.num_uavs() + u)];
              o.ends[size_t(k)] += term[size_t(k)] | trunc[size_t(k)];
            });
      }
      finish(v, o);
      EXPECT_EQ(o.obs, ref.obs) << threads << " threads, batch " << batch;
      EXPECT_EQ(o.reward_sum, ref.reward_sum) << threads << " threads, batch " << batch;
      EXPECT_EQ(o.ends, ref.ends);
      EXPECT_EQ(o.state, ref.state);
    }
  }
  EXPECT_GE(ref.ends[0], 2);
}

TEST(VecEnv, RunsOnASharedPoolWithAStaticSplit) {
  Scenario s = testing::duel_scenario(2, 1);
  WorkerPool pool(2);
  VecEnv v(s, 5, 1, pool);
  EXPECT_EQ(&v.pool(), &pool);
  EXPECT_EQ(v.threads(), 2);
  EXPECT_EQ(v.env_begin(0), 0);
  EXPECT_EQ(v.env_end(0), v.env_begin(1));
  EXPECT_EQ(v.env_end(1), 5);
  std::vector<int> seen(5, -1);
  v.run_steps(3, [&](int k, int, std::span<UavAction>) { seen[size_t(k)]++; });
  for (int k : seen) EXPECT_EQ(k, 2);
  EXPECT_EQ(v.arena(4).state().step, 3);
  // The pool still serves other parallel loops afterwards.
  std::vector<int> hits(7, 0);
  pool.parallel_for(7, [&](int t) { hits[size_t(t)]++; });
  for (int h : hits) EXPECT_EQ(h, 1);
}

// Episodes::ByCaller (the trainer's rounds): an env runs only the episodes the
// caller starts, with the caller's seeds, and stays as it ended — the same
// battle a lone Arena fights with that seed and those actions.
TEST(VecEnv, ByCallerRunsTheStartedEpisodesOnlyAndKeepsTheFinalState) {
  Scenario s = testing::duel_scenario(2, 1);
  s.max_steps = 40;
  WorkerPool pool(2);
  for (int workers : {1, 0}) {
    VecEnv v(s, 3, 1, pool, {Episodes::ByCaller, workers});
    EXPECT_EQ(v.threads(), workers == 1 ? 1 : 2);
    std::vector<float> rew(size_t(3 * v.num_uavs()));
    std::vector<uint8_t> term(3), trunc(3);
    v.bind({nullptr, rew.data(), term.data(), trunc.data()});
    v.reset();
    for (int k = 0; k < 3; ++k) EXPECT_FALSE(v.running(k));
    v.start(0, 1234);
    v.start(2, 99);
    Arena ref(s);
    ref.reset(1234);
    std::vector<UavAction> acts(size_t(3 * v.num_uavs()));
    int steps = 0;
    while (v.running(0)) {
      Rng r{uint64_t(steps)};
      for (auto& a : acts) {
        a.roll_rate = r.uniform(-1.0f, 1.0f);
        a.thrust = r.uniform(-1.0f, 1.0f);
        a.radar = int16_t(r.below(11));
      }
      v.step(acts);
      ref.step(std::span<const UavAction>(acts.data(), size_t(v.num_uavs())));
      ++steps;
      ASSERT_LE(steps, 40);
    }
    EXPECT_EQ(term[0] | trunc[0], 1);
    // Ended, not reset: the arena holds the final state, equal to the lone arena's.
    EXPECT_TRUE(v.arena(0).state().done());
    EXPECT_EQ(testing::state_hash(v.arena(0).state()), testing::state_hash(ref.state()));
    EXPECT_EQ(v.last_metrics(0, 0).length, steps);
    // Env 1 was never started: not stepped. Env 2 ran in step with env 0.
    EXPECT_EQ(v.arena(1).state().step, 0);
    EXPECT_FALSE(v.running(2));
    EXPECT_EQ(v.arena(2).episode_seed(), 99u);
    // A further step changes nothing.
    const uint64_t before = testing::state_hash(v.arena(0).state());
    v.step(acts);
    EXPECT_EQ(testing::state_hash(v.arena(0).state()), before);
  }
  VecEnv autos(s, 1, 1, pool);
  EXPECT_TRUE(autos.running(0));
  EXPECT_THROW(autos.start(0, 5), std::logic_error);
}

TEST(WorkerPool, ForEachWorkerRunsOncePerWorkerAndRethrows) {
  WorkerPool pool(2);
  std::vector<int> ran(2, 0);
  for (int rep = 0; rep < 100; ++rep) pool.for_each_worker([&](int w) { ran[size_t(w)]++; });
  EXPECT_EQ(ran[0], 100);
  EXPECT_EQ(ran[1], 100);
  EXPECT_THROW(pool.for_each_worker([&](int w) {
    if (w == 1) throw std::runtime_error("worker 1");
  }),
               std::runtime_error);
  pool.for_each_worker([&](int w) { ran[size_t(w)]++; });  // usable after an exception
  EXPECT_EQ(ran[1], 101);
}

// Stealable jobs (Python's per-step hand-off): every task runs exactly once
// whichever thread takes it, the first exception comes back, and a job larger
// than the claims allocated is refused.
TEST(WorkerPool, StealableJobsRunEveryTaskOnceAndRethrow) {
  WorkerPool pool(2, {500, 9});
  std::vector<int> ran(9, 0);
  for (int rep = 0; rep < 300; ++rep)
    pool.for_each_task_stealing(rep % 9 + 1, 2, [&](int t) { ran[size_t(t)]++; });
  for (int t = 0; t < 9; ++t) {
    int expected = 0;  // jobs with more than t tasks
    for (int rep = 0; rep < 300; ++rep) expected += rep % 9 + 1 > t ? 1 : 0;
    EXPECT_EQ(ran[size_t(t)], expected) << "task " << t;
  }
  EXPECT_THROW(pool.for_each_task_stealing(4, 2, [&](int t) {
    if (t == 3) throw std::runtime_error("task 3");
  }),
               std::runtime_error);
  EXPECT_THROW(pool.for_each_task_stealing(10, 2, [](int) {}), std::invalid_argument);
  // Static jobs still reach every worker after stealable ones.
  std::vector<int> per(2, 0);
  pool.for_each_worker([&](int w) { per[size_t(w)]++; });
  EXPECT_EQ(per[0], 1);
  EXPECT_EQ(per[1], 1);
}

// VecEnvOptions::steal changes who steps an env, never the bytes; the final
// observation of an auto-reset episode is the one a lone Arena ends on.
TEST(VecEnv, StealingStepGivesTheSameBytesAndTheFinalObservation) {
  Scenario s = testing::duel_scenario(3, 1);
  s.max_steps = 20;
  const int envs = 5;
  WorkerPool plain(2), stealing(2, {1000, envs});
  VecEnv a(s, envs, 3, plain), b(s, envs, 3, stealing, {Episodes::AutoReset, 0, true});
  const size_t S = size_t(a.obs_stride()) * envs, R = size_t(a.num_uavs()) * envs;
  std::vector<float> oa(S), ob(S), fa(S, -2.0f), fb(S, -2.0f), ra(R), rb(R);
  std::vector<uint8_t> ta(envs), tb(envs), ua(envs), ub(envs);
  a.bind({oa.data(), ra.data(), ta.data(), ua.data(), fa.data()});
  b.bind({ob.data(), rb.data(), tb.data(), ub.data(), fb.data()});
  a.reset();
  b.reset();
  Arena lone(s);
  lone.reset(mix_seed(mix_seed(3, 2), 0));  // env 2's first episode
  std::vector<float> lone_obs(size_t(a.obs_stride()));
  std::vector<UavAction> acts(R);
  Rng r(5);
  for (int i = 0; i < 20; ++i) {
    for (auto& x : acts) {
      x.roll_rate = r.uniform(-1.0f, 1.0f);
      x.thrust = r.uniform(-1.0f, 1.0f);
    }
    a.step(acts);
    b.step(acts);
    lone.step(std::span<const UavAction>(acts.data() + 2 * size_t(a.num_uavs()), size_t(a.num_uavs())));
    EXPECT_EQ(oa, ob);
    EXPECT_EQ(ra, rb);
    EXPECT_EQ(ua, ub);
    if (i < 19) {
      EXPECT_EQ(fa, std::vector<float>(S, -2.0f));  // untouched until an episode ends
    }
  }
  EXPECT_EQ(ua[2], 1);
  EXPECT_EQ(fa, fb);
  const int n_red = lone.team_size(0);
  for (int slot = 0; slot < a.num_uavs(); ++slot) {
    const int t = slot < n_red ? 0 : 1;
    lone.observe(t, t == 0 ? slot : slot - n_red, lone_obs.data() + a.obs_offset(slot));
  }
  const float* final2 = fa.data() + 2 * size_t(a.obs_stride());
  EXPECT_TRUE(std::equal(lone_obs.begin(), lone_obs.end(), final2));
  EXPECT_FALSE(std::equal(lone_obs.begin(), lone_obs.end(), oa.data() + 2 * size_t(a.obs_stride())));
}

// Env k's actions at its step i: a function of (k, i) only, so a run stepped
// env by env in any order flies the same trajectories as one stepped together.
void actions_of(int k, int i, std::span<UavAction> out) {
  Rng r(mix_seed(uint64_t(k) * 1000003u + uint64_t(i), 17));
  for (auto& a : out) {
    a.roll_rate = r.uniform(-1.0f, 1.0f);
    a.thrust = r.uniform(-1.0f, 1.0f);
    a.radar = int16_t(r.below(3));
    a.attack = int16_t(r.below(3));
  }
}

// Per env, every step's obs, rewards, flags and final obs, in the env's own order.
struct EnvTrace {
  std::vector<float> obs, rewards, final_obs;
  std::vector<uint8_t> done;
};

// send()/recv() from the caller with the envs coming back in whatever order
// the threads finish them: each env's sequence of rows equals the one step()
// gives with the same actions, for 1, 2 and 3 workers, across auto-resets.
TEST(VecEnv, SendRecvGivesEachEnvTheBytesOfStep) {
  Scenario s = testing::duel_scenario(3, 1);
  s.max_steps = 25;  // several auto-resets in 80 steps
  const int envs = 5, steps = 80;
  auto trace_of = [&](int threads, bool async) {
    WorkerPool pool(threads, {200, envs});
    VecEnv v(s, envs, 11, pool);
    const int U = v.num_uavs(), S = v.obs_stride();
    std::vector<float> obs(size_t(envs * S)), rew(size_t(envs * U)), fin(size_t(envs * S), 0.0f);
    std::vector<uint8_t> term(envs), trunc(envs);
    v.bind({obs.data(), rew.data(), term.data(), trunc.data(), fin.data()});
    v.reset();
    std::vector<EnvTrace> t(envs);
    auto record = [&](int k) {
      EnvTrace& e = t[size_t(k)];
      e.obs.insert(e.obs.end(), obs.begin() + k * S, obs.begin() + (k + 1) * S);
      e.rewards.insert(e.rewards.end(), rew.begin() + k * U, rew.begin() + (k + 1) * U);
      const bool d = term[size_t(k)] || trunc[size_t(k)];
      e.done.push_back(uint8_t(term[size_t(k)] * 2 + trunc[size_t(k)]));
      if (d) e.final_obs.insert(e.final_obs.end(), fin.begin() + k * S, fin.begin() + (k + 1) * S);
    };
    std::vector<UavAction> acts(size_t(envs * U));
    if (!async) {
      for (int i = 0; i < steps; ++i) {
        for (int k = 0; k < envs; ++k) actions_of(k, i, std::span(acts).subspan(size_t(k * U), size_t(U)));
        v.step(acts);
        for (int k = 0; k < envs; ++k) record(k);
      }
      return t;
    }
    std::vector<int> count(envs, 0), ids(envs);
    for (int k = 0; k < envs; ++k) {
      actions_of(k, 0, std::span(acts).subspan(0, size_t(U)));
      const int id[1] = {k};
      v.send(id, std::span(acts).subspan(0, size_t(U)));
    }
    int left = envs * steps;
    while (left > 0) {
      const int n = v.recv(1 + left % 2, ids);  // one or two at a time, as they come
      EXPECT_GE(n, 1);
      for (int j = 0; j < n; ++j) {
        const int k = ids[size_t(j)];
        record(k);
        --left;
        if (++count[size_t(k)] < steps) {
          actions_of(k, count[size_t(k)], std::span(acts).subspan(size_t(j * U), size_t(U)));
        }
      }
      // Send back every returned env that has steps left, in one call.
      std::vector<int> again;
      std::vector<UavAction> again_acts;
      for (int j = 0; j < n; ++j)
        if (count[size_t(ids[size_t(j)])] < steps) {
          again.push_back(ids[size_t(j)]);
          again_acts.insert(again_acts.end(), acts.begin() + j * U, acts.begin() + (j + 1) * U);
        }
      if (!again.empty()) v.send(again, again_acts);
    }
    EXPECT_EQ(v.in_flight(), 0);
    return t;
  };
  const std::vector<EnvTrace> ref = trace_of(1, false);
  int episodes = 0;
  for (const EnvTrace& e : ref) episodes += int(std::count_if(e.done.begin(), e.done.end(), [](uint8_t d) { return d; }));
  EXPECT_GE(episodes, 10);
  for (int threads : {1, 2, 3}) {
    const std::vector<EnvTrace> got = trace_of(threads, true);
    for (int k = 0; k < envs; ++k) {
      EXPECT_EQ(got[size_t(k)].obs, ref[size_t(k)].obs) << "env " << k << ", " << threads << " threads";
      EXPECT_EQ(got[size_t(k)].rewards, ref[size_t(k)].rewards) << "env " << k;
      EXPECT_EQ(got[size_t(k)].done, ref[size_t(k)].done) << "env " << k;
      EXPECT_EQ(got[size_t(k)].final_obs, ref[size_t(k)].final_obs) << "env " << k;
    }
  }
}

// What send()/recv() refuse, and that a refused send queues nothing; step()
// waits for nobody (it refuses while envs are in flight), reset() drains them.
TEST(VecEnv, SendRefusesBadIdsAndStepRefusesWhileEnvsAreInFlight) {
  Scenario s = testing::duel_scenario(3, 1);
  WorkerPool pool(2, {200, 4});
  VecEnv v(s, 4, 5, pool);
  v.reset();
  const size_t U = size_t(v.num_uavs());
  std::vector<UavAction> acts(4 * U);
  std::vector<int> ids(4);
  const int one[1] = {1}, two[2] = {2, 2}, bad[2] = {0, 4};
  v.send(one, acts);
  EXPECT_EQ(v.in_flight(), 1);
  EXPECT_THROW(v.send(one, acts), std::logic_error);           // still in flight
  EXPECT_THROW(v.send(two, acts), std::invalid_argument);      // twice in one call
  EXPECT_THROW(v.send(bad, acts), std::out_of_range);          // env 4 of 4
  EXPECT_THROW(v.send(std::span(bad, 1), std::span(acts).subspan(0, U - 1)), std::invalid_argument);
  EXPECT_EQ(v.in_flight(), 1);                                 // env 0 of `bad` was not queued
  EXPECT_THROW(v.step(acts), std::logic_error);
  EXPECT_THROW(v.recv(1, std::span<int>()), std::invalid_argument);
  EXPECT_EQ(v.recv(3, ids), 1);  // asks for 3, only 1 in flight
  EXPECT_EQ(ids[0], 1);
  EXPECT_EQ(v.recv(1, ids), 0);  // nothing in flight
  v.step(acts);                  // synchronous again
  v.send(one, acts);
  const int rest[3] = {0, 2, 3};
  v.send(rest, acts);
  v.reset();                     // waits for the four, drops them
  EXPECT_EQ(v.in_flight(), 0);
  EXPECT_EQ(v.recv(1, ids), 0);
  v.send(one, acts);             // usable after the reset
  EXPECT_EQ(v.recv(1, ids), 1);
}

// A background job runs on workers 1.. while the caller is free, and the pool
// refuses other jobs until it is joined.
TEST(WorkerPool, BackgroundJobRunsOnTheWorkersWhileTheCallerIsFree) {
  WorkerPool pool(3);
  std::atomic<int> started{0};
  std::atomic<bool> release{false};
  auto job = [&](int w) {
    started.fetch_add(w);
    while (!release.load()) std::this_thread::yield();
  };
  pool.start_background(job);
  while (started.load() != 1 + 2) std::this_thread::yield();  // workers 1 and 2, not 0
  EXPECT_TRUE(pool.background_running());
  EXPECT_THROW(pool.for_each_worker([](int) {}), std::logic_error);
  EXPECT_THROW(pool.for_each_task_stealing(1, 1, [](int) {}), std::logic_error);
  release.store(true);
  pool.join_background();
  EXPECT_FALSE(pool.background_running());
  std::vector<int> per(3, 0);
  pool.for_each_worker([&](int w) { per[size_t(w)]++; });
  EXPECT_EQ(per, (std::vector<int>{1, 1, 1}));
  auto fails = [](int w) {
    if (w == 2) throw std::runtime_error("worker 2");
  };
  pool.start_background(fails);
  EXPECT_THROW(pool.join_background(), std::runtime_error);
}

}  // namespace
}  // namespace skyisle::sim
