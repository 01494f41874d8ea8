// Tests for rl/prioritized_replay: next observation by index across episodes and
// streams, n-step targets at sample time, readiness, ring wrap-around, PER
// frequencies and IS weights, uniform mode, action storage.
#include "rl/prioritized_replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

long rl_test_malloc_calls();  // tests/rl/test_mlp.cpp: process-wide malloc counter

namespace skyisle::rl {
namespace {

constexpr int kObs = 3;  // per agent: {stream, t, agent}; small integers are exact in float16

ReplayConfig make_config(size_t capacity, int streams, int n, bool prioritized = true) {
  ReplayConfig c;
  c.capacity = capacity;
  c.num_streams = streams;
  c.n_step = n;
  c.gamma = 0.9f;
  c.prioritized = prioritized;
  c.agents = {AgentSpec{kObs, 1, {3}}, AgentSpec{kObs, 1, {3}}};
  return c;
}

struct Writer {
  PrioritizedReplay& rb;
  std::vector<float> obs, act, rew, fin;
  explicit Writer(PrioritizedReplay& r)
      : rb(r), obs(r.total_obs()), act(r.total_act()), rew(r.num_agents()), fin(r.total_obs()) {}
  static void fill(std::vector<float>& o, int stream, int t) {
    for (int a = 0; a < 2; ++a) {
      o[a * kObs + 0] = float(stream);
      o[a * kObs + 1] = float(t);
      o[a * kObs + 2] = float(a);
    }
  }
  // Reward of agent a at step t: t + 100 a (so n-step sums are checkable).
  void add(int stream, int t, bool term = false, bool trunc = false, bool with_final = true) {
    fill(obs, stream, t);
    for (int a = 0; a < 2; ++a) {
      act[a * 4 + 0] = 0.25f * float(a + 1);
      for (int k = 0; k < 3; ++k) act[a * 4 + 1 + k] = (k == (t + a) % 3) ? 0.6f : 0.2f;
      rew[a] = float(t + 100 * a);
    }
    fill(fin, stream, t + 1);
    rb.add(stream, obs.data(), act.data(), rew.data(), term, trunc,
           (term || trunc) && with_final ? fin.data() : nullptr);
  }
};

struct Row {
  ReplayBatchStorage s;
  explicit Row(const PrioritizedReplay& rb) : s(1, rb.total_obs(), rb.total_act(), rb.num_agents()) {}
  int stream() const { return int(s.obs[0]); }
  int t() const { return int(s.obs[1]); }
  int next_t() const { return int(s.next_obs[1]); }
  int next_stream() const { return int(s.next_obs[0]); }
};

TEST(PrioritizedReplay, NextObservationByIndexAcrossEpisodesAndStreams) {
  PrioritizedReplay rb(make_config(100, 2, 1));
  Writer w(rb);
  // Interleaved: stream 0 terminates after t=3, stream 1 truncates after t=2.
  for (int t = 0; t < 4; ++t) {
    w.add(0, t, t == 3, false);
    if (t < 3) w.add(1, t, false, t == 2);
  }
  w.add(0, 0);  // new episodes start again at t = 0
  w.add(1, 0);
  w.add(0, 1);
  w.add(1, 1);
  // Ready: stream 0: 4 + 1 (t=0 of ep 2), stream 1: 3 + 1 -> 9 transitions.
  EXPECT_EQ(rb.sampleable(), 9u);
  EXPECT_EQ(rb.size(), 4u + 1 + 3 + 1 + 4);  // 11 transitions + 2 final-obs slots
  Row r(rb);
  int checked = 0;
  for (uint32_t s = 0; s < rb.size(); ++s) {
    if (!rb.is_sampleable(s)) continue;
    rb.gather(s, 0, r.s.view());
    EXPECT_EQ(r.next_stream(), r.stream()) << "slot " << s;
    EXPECT_EQ(r.next_t(), r.t() + 1) << "slot " << s;
    const bool terminal = r.stream() == 0 && r.t() == 3;
    EXPECT_FLOAT_EQ(r.s.discount[0], terminal ? 0.0f : 0.9f) << "slot " << s;
    EXPECT_FLOAT_EQ(r.s.returns[1], float(r.t() + 100));
    ++checked;
  }
  EXPECT_EQ(checked, 9);
}

TEST(PrioritizedReplay, NStepTargetsWithTerminalAndTruncation) {
  PrioritizedReplay rb(make_config(100, 2, 3));
  Writer w(rb);
  for (int t = 0; t < 5; ++t) w.add(0, t, t == 4, false);       // terminal after t = 4
  for (int t = 0; t < 4; ++t) w.add(1, t, false, t == 3);       // truncated after t = 3
  Row r(rb);
  std::map<std::pair<int, int>, bool> seen;
  for (uint32_t s = 0; s < rb.size(); ++s) {
    if (!rb.is_sampleable(s)) continue;
    rb.gather(s, 0, r.s.view());
    const int st = r.stream(), t = r.t();
    const int end = st == 0 ? 4 : 3;  // last step of the episode
    const int m = std::min(3, end - t + 1);
    double R0 = 0, R1 = 0, team = 0, g = 1;
    for (int k = 0; k < m; ++k) {
      R0 += g * (t + k);
      R1 += g * (t + k + 100);
      team += g * (t + k + 50);
      g *= 0.9;
    }
    EXPECT_EQ(r.s.steps[0], m) << st << "/" << t;
    EXPECT_NEAR(r.s.returns[0], R0, 1e-4) << st << "/" << t;
    EXPECT_NEAR(r.s.returns[1], R1, 1e-4);
    EXPECT_NEAR(r.s.team_return[0], team, 1e-4);
    const bool terminal_in_window = st == 0 && t + m - 1 == 4;
    EXPECT_NEAR(r.s.discount[0], terminal_in_window ? 0.0 : g, 1e-6) << st << "/" << t;
    EXPECT_EQ(r.next_t(), t + m) << "bootstrap state s_{t+m}";
    seen[{st, t}] = true;
  }
  EXPECT_EQ(seen.size(), 9u);
  // Hand-computed: stream 0, t = 3 -> m = 2, R0 = 3 + 0.9*4 = 6.6, terminal.
  // Stream 1, t = 2 -> m = 2 (truncation), R0 = 2 + 2.7 = 4.7, discount 0.81.
}

TEST(PrioritizedReplay, WindowBecomesSampleableOnlyWhenComplete) {
  PrioritizedReplay rb(make_config(100, 1, 3));
  Writer w(rb);
  w.add(0, 0);
  w.add(0, 1);
  w.add(0, 2);
  EXPECT_EQ(rb.sampleable(), 0u);
  w.add(0, 3);  // s_3 now stored: window of t = 0 complete
  EXPECT_EQ(rb.sampleable(), 1u);
  EXPECT_TRUE(rb.is_sampleable(0));
  w.add(0, 4, false, true);  // truncation completes every pending window
  EXPECT_EQ(rb.sampleable(), 5u);
  EXPECT_FALSE(rb.is_sampleable(5));  // the final-observation slot is never sampled
  sim::Rng rng(1);
  ReplayBatchStorage b(64, rb.total_obs(), rb.total_act(), 2);
  rb.sample(64, 0.4, rng, b.view());
  for (int j = 0; j < 64; ++j) EXPECT_LT(b.indices[j], 5u);
}

TEST(PrioritizedReplay, WrapAroundKeepsEveryWindowConsistent) {
  PrioritizedReplay rb(make_config(50, 3, 3));
  Writer w(rb);
  sim::Rng rng(99);
  int t[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const int s = int(rng.below(3));
    const uint32_t u = rng.below(20);
    const bool term = u == 0, trunc = u == 1;
    w.add(s, t[s], term, trunc, /*with_final=*/!(term && (i % 2)));
    t[s] = (term || trunc) ? 0 : t[s] + 1;
  }
  EXPECT_EQ(rb.size(), 50u);
  EXPECT_GT(rb.sampleable(), 20u);
  Row r(rb);
  for (uint32_t s = 0; s < 50; ++s) {
    if (!rb.is_sampleable(s)) continue;
    rb.gather(s, 0, r.s.view());
    const int m = r.s.steps[0];
    double R0 = 0, g = 1;
    for (int k = 0; k < m; ++k, g *= 0.9) R0 += g * (r.t() + k);
    EXPECT_NEAR(r.s.returns[0], R0, 1e-3) << "slot " << s;
    if (r.s.discount[0] > 0.0f) {
      EXPECT_EQ(r.next_stream(), r.stream()) << "slot " << s;
      EXPECT_EQ(r.next_t(), r.t() + m) << "slot " << s;
      EXPECT_NEAR(r.s.discount[0], g, 1e-6);
    }
  }
  ReplayBatchStorage b(256, rb.total_obs(), rb.total_act(), 2);
  rb.sample(256, 0.5, rng, b.view());  // must not throw on any sampled window
}

// Fills one long truncated episode of `steps` transitions.
void fill_episode(PrioritizedReplay& rb, int steps) {
  Writer w(rb);
  for (int t = 0; t < steps; ++t) w.add(0, t, false, t == steps - 1);
}

TEST(PrioritizedReplay, SamplingFrequenciesMatchPriorityToTheAlpha) {
  const int N = 40;
  PrioritizedReplay rb(make_config(64, 1, 1));
  fill_episode(rb, N);
  ASSERT_EQ(rb.sampleable(), size_t(N));
  std::vector<uint32_t> idx(N);
  std::vector<float> td(N);
  for (int i = 0; i < N; ++i) {
    idx[i] = uint32_t(i);
    td[i] = 0.05f + 0.1f * float((i * 7) % N);  // spread 0.05 .. 3.95
  }
  rb.update_priorities(idx.data(), td.data(), N);
  std::vector<double> p(N);
  double total = 0;
  for (int i = 0; i < N; ++i) total += p[i] = std::pow(double(td[i]) + 1e-6, 0.6);
  sim::Rng rng(2024);
  const int B = 256, rounds = 400;  // 102,400 draws
  ReplayBatchStorage b(B, rb.total_obs(), rb.total_act(), 2);
  std::vector<int> count(N, 0);
  const double beta = 0.4, p_min = *std::min_element(p.begin(), p.end());
  for (int r = 0; r < rounds; ++r) {
    rb.sample(B, beta, rng, b.view());
    for (int j = 0; j < B; ++j) {
      const uint32_t s = b.indices[j];
      ++count[s];
      // IS weight w = (N P(i))^-beta / max w = (p_i / p_min)^-beta.
      ASSERT_NEAR(b.weights[j], std::pow(p[s] / p_min, -beta), 1e-5);
      ASSERT_EQ(int(b.obs[size_t(j) * rb.total_obs() + 1]), int(s));  // row j is timestep s
    }
  }
  double chi2 = 0, worst_rel = 0;
  for (int i = 0; i < N; ++i) {
    const double e = double(B) * rounds * p[i] / total;
    chi2 += (count[i] - e) * (count[i] - e) / e;
    worst_rel = std::max(worst_rel, std::fabs(count[i] - e) / e);
  }
  EXPECT_LT(chi2, 73.4);  // chi-square 39 dof, 0.001 critical value
  EXPECT_LT(worst_rel, 0.1);
}

TEST(PrioritizedReplay, NewSamplesGetTheMaxPriority) {
  PrioritizedReplay rb(make_config(64, 1, 1));
  Writer w(rb);
  w.add(0, 0);
  w.add(0, 1);
  EXPECT_NEAR(rb.priority(0), 1.0, 1e-12);  // initial max priority 1
  const uint32_t i0 = 0;
  const float big = 5.0f;
  rb.update_priorities(&i0, &big, 1);
  EXPECT_NEAR(rb.max_priority(), 5.0 + 1e-6, 1e-9);
  w.add(0, 2);  // makes slot 1 ready
  EXPECT_NEAR(rb.priority(1), std::pow(5.0 + 1e-6, 0.6), 1e-9);
  const float small = 0.0f;
  rb.update_priorities(&i0, &small, 1);
  EXPECT_NEAR(rb.priority(0), std::pow(1e-6, 0.6), 1e-12);
  const uint32_t not_ready = 2;
  rb.update_priorities(&not_ready, &big, 1);  // not sampleable yet: ignored
  EXPECT_EQ(rb.priority(2), 0.0);
  const float nan = std::nanf("");
  EXPECT_THROW(rb.update_priorities(&i0, &nan, 1), std::invalid_argument);
}

TEST(PrioritizedReplay, UniformModeIgnoresPriorities) {
  const int N = 30;
  PrioritizedReplay rb(make_config(64, 1, 1, /*prioritized=*/false));
  fill_episode(rb, N);
  std::vector<uint32_t> idx(N);
  std::vector<float> td(N);
  for (int i = 0; i < N; ++i) {
    idx[i] = uint32_t(i);
    td[i] = float(i * i);
  }
  rb.update_priorities(idx.data(), td.data(), N);
  sim::Rng rng(5);
  ReplayBatchStorage b(256, rb.total_obs(), rb.total_act(), 2);
  std::vector<int> count(N, 0);
  for (int r = 0; r < 400; ++r) {
    rb.sample(256, 0.4, rng, b.view());
    for (int j = 0; j < 256; ++j) {
      ++count[b.indices[j]];
      ASSERT_EQ(b.weights[j], 1.0f);
    }
  }
  const double e = 256.0 * 400 / N;
  double chi2 = 0;
  for (int c : count) chi2 += (c - e) * (c - e) / e;
  EXPECT_LT(chi2, 58.3);  // 29 dof, 0.001
}

TEST(PrioritizedReplay, ActionsStoredAsExecutedOneHotOrSoft) {
  for (bool soft : {false, true}) {
    ReplayConfig c = make_config(16, 1, 1);
    c.store_soft_actions = soft;
    PrioritizedReplay rb(c);
    Writer w(rb);
    w.add(0, 4);
    w.add(0, 5);
    Row r(rb);
    rb.gather(0, 0, r.s.view());
    for (int a = 0; a < 2; ++a) {
      EXPECT_FLOAT_EQ(r.s.actions[a * 4], 0.25f * float(a + 1));
      for (int k = 0; k < 3; ++k) {
        const bool hot = k == (4 + a) % 3;
        const float expect = soft ? (hot ? 0.6f : 0.2f) : (hot ? 1.0f : 0.0f);
        EXPECT_NEAR(r.s.actions[a * 4 + 1 + k], expect, 2.5e-4f) << "soft=" << soft;
      }
    }
  }
}

TEST(PrioritizedReplay, AddSampleAndUpdateDoNotAllocate) {
  PrioritizedReplay rb(make_config(64, 2, 3));
  Writer w(rb);
  ReplayBatchStorage b(32, rb.total_obs(), rb.total_act(), 2);
  std::vector<float> td(32, 0.7f);
  sim::Rng rng(3);
  w.add(0, 0);
  const long before = rl_test_malloc_calls();
  for (int t = 1; t < 200; ++t) {
    w.add(t % 2, t, false, t % 17 == 0);
    if (rb.sampleable() > 0) {
      rb.sample(32, 0.5, rng, b.view());
      rb.update_priorities(b.indices.data(), td.data(), 32);
    }
  }
  EXPECT_EQ(rl_test_malloc_calls() - before, 0);
}

TEST(PrioritizedReplay, SamplingIsDeterministic) {
  PrioritizedReplay rb(make_config(64, 1, 3));
  fill_episode(rb, 40);
  ReplayBatchStorage a(32, rb.total_obs(), rb.total_act(), 2), b(32, rb.total_obs(), rb.total_act(), 2);
  sim::Rng r1(8), r2(8);
  rb.sample(32, 0.4, r1, a.view());
  rb.sample(32, 0.4, r2, b.view());
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.returns, b.returns);
}

TEST(PrioritizedReplay, RejectsBadConfigAndInput) {
  ReplayConfig c = make_config(16, 1, 1);
  c.agents.clear();
  EXPECT_THROW(PrioritizedReplay{c}, std::invalid_argument);
  c = make_config(16, 1, 0);
  EXPECT_THROW(PrioritizedReplay{c}, std::invalid_argument);
  c = make_config(16, 1, 1);
  c.agents[1].discrete_heads = {300};
  EXPECT_THROW(PrioritizedReplay{c}, std::invalid_argument);
  PrioritizedReplay rb(make_config(16, 2, 1));
  Writer w(rb);
  EXPECT_THROW(w.add(2, 0), std::invalid_argument);
  EXPECT_THROW(w.add(0, 0, false, true, /*with_final=*/false), std::invalid_argument);
  sim::Rng rng(1);
  ReplayBatchStorage b(4, rb.total_obs(), rb.total_act(), 2);
  EXPECT_THROW(rb.sample(4, 0.4, rng, b.view()), std::logic_error);
}

TEST(PrioritizedReplay, MemoryFootprintOfTenVersusTen) {
  // 10 agents x 200 obs floats, 5e5 slots: float16 observations keep the buffer
  // near 2 GB. Computed from a small buffer of the same shape (per-slot bytes).
  ReplayConfig c;
  c.capacity = 1000;
  for (int a = 0; a < 10; ++a) c.agents.push_back(AgentSpec{200, 2, {11, 12, 11}});
  PrioritizedReplay rb(c);
  const double per_slot = double(rb.memory_bytes()) / 1000.0;
  EXPECT_LT(per_slot * 5e5, 2.15e9);
  EXPECT_GT(per_slot, 2.0 * 2000);  // at least the observation halves
}

TEST(PrioritizedReplay, SlotBytesIsTheColumnsAndWithPerTheTreeLeaves) {
  // 10 agents x (200 obs floats, 2 continuous, 3 heads), 7 critic-only floats:
  // obs 2 x 2007, act_half 2 x 20, act_idx 30, rew 4 x 10, next 4, flags 1,
  // stream 2, seq 8 = 4139 bytes; + 16 for the sum and min tree leaves with PER.
  std::vector<AgentSpec> agents(10, AgentSpec{200, 2, {11, 12, 11}});
  EXPECT_EQ(PrioritizedReplay::slot_bytes(agents, false, 7), 4139.0);
  EXPECT_EQ(PrioritizedReplay::slot_bytes(agents, true, 7), 4155.0);
  EXPECT_EQ(PrioritizedReplay::slot_bytes(agents, true), 4141.0);
  // The allocated columns are exactly capacity slots of slot_bytes (the tree apart).
  ReplayConfig c;
  c.capacity = 1000;
  c.critic_obs = 7;
  c.agents = agents;
  PrioritizedReplay rb(c);
  EXPECT_EQ(double(rb.memory_bytes() - SumTree(1000).memory_bytes()),
            1000.0 * PrioritizedReplay::slot_bytes(agents, false, 7));
}

}  // namespace
}  // namespace skyisle::rl
