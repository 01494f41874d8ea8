// bench/bench_rl.cpp — the numerical core of the trainer (README "Performance"):
// MLP forward+backward at batch 256 for 7v7 / 10v10 critics and actors, one
// agent's full MADDPG-style update, and PER sampling from a 5e5 buffer.
// Shapes: per-agent obs 120 (7v7) / 160 (10v10) floats, actions 2 continuous +
// radar 11 + jammer 12 + attack N+1 (rl/ actor-output layout); critic input =
// all learning agents' obs + actions (CTDE), 64-64 hidden (paper Table 2).
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "rl/adam.h"
#include "rl/mlp.h"
#include "rl/prioritized_replay.h"

namespace {

using namespace skyisle;

struct Scale {
  int agents, obs, act;
};
Scale scale_of(int n) { return n == 7 ? Scale{7, 120, 2 + 11 + 12 + 8} : Scale{10, 160, 2 + 11 + 12 + 11}; }

std::vector<float> random_vec(size_t n, uint64_t seed) {
  sim::Rng rng(seed);
  std::vector<float> v(n);
  for (float& x : v) x = rng.uniform(-1.0f, 1.0f);
  return v;
}

// A centralized critic at batch 256: (all obs + actions) -> 64 -> 64 -> 1,
// initialised, with a random input batch x and output gradient d.
struct CriticAtBatch {
  static constexpr int B = 256;
  explicit CriticAtBatch(const Scale& s)
      : in(s.agents * (s.obs + s.act)), net(rl::MlpShape{in, {64, 64}, 1}, B),
        x(random_vec(size_t(B) * in, 2)), d(random_vec(B, 3)) {
    sim::Rng rng(1);
    net.init(rng);
  }
  int in;
  rl::Mlp net;
  std::vector<float> x, d;
};

// Critic forward + backward (param grads).
void BM_CriticForwardBackward(benchmark::State& st) {
  CriticAtBatch c(scale_of(int(st.range(0))));
  const int B = c.B;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.net.forward(c.x.data(), B));
    benchmark::DoNotOptimize(c.net.backward(c.d.data(), B, true, false));
  }
  st.counters["critic_in"] = c.in;
  st.counters["samples/s"] = benchmark::Counter(double(B) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CriticForwardBackward)->Arg(7)->Arg(10)->Unit(benchmark::kMicrosecond);

// Critic as used by the actor update: forward + dQ/d(input) only.
void BM_CriticInputGradient(benchmark::State& st) {
  CriticAtBatch c(scale_of(int(st.range(0))));
  const int B = c.B;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.net.forward(c.x.data(), B));
    benchmark::DoNotOptimize(c.net.backward(c.d.data(), B, false, true));
  }
}
BENCHMARK(BM_CriticInputGradient)->Arg(7)->Arg(10)->Unit(benchmark::kMicrosecond);

// The actor update's critic pass: forward + dQ/d(a_i) for one agent's block.
void BM_CriticActionGradient(benchmark::State& st) {
  const Scale s = scale_of(int(st.range(0)));
  CriticAtBatch c(s);
  const int B = c.B;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.net.forward(c.x.data(), B));
    benchmark::DoNotOptimize(c.net.input_grad_range(c.d.data(), B, c.in - s.act, s.act));
  }
}
BENCHMARK(BM_CriticActionGradient)->Arg(7)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_ActorForwardBackward(benchmark::State& st) {
  const Scale s = scale_of(int(st.range(0)));
  const int B = 256;
  rl::Mlp net(rl::MlpShape{s.obs, {64, 64}, s.act}, B);
  sim::Rng rng(1);
  net.init(rng);
  const auto x = random_vec(size_t(B) * s.obs, 2), d = random_vec(size_t(B) * s.act, 3);
  for (auto _ : st) {
    benchmark::DoNotOptimize(net.forward(x.data(), B));
    benchmark::DoNotOptimize(net.backward(d.data(), B, true, false));
  }
}
BENCHMARK(BM_ActorForwardBackward)->Arg(7)->Arg(10)->Unit(benchmark::kMicrosecond);

// One agent's MADDPG update network work (no env, no replay): target actor on
// next obs for every agent is counted once per agent (shared in practice),
// target critic forward, critic forward+backward+Adam, actor forward, critic
// input gradient, actor backward+Adam, two soft updates. Agents x this = one
// training update of the whole team on one thread.
void BM_AgentUpdate(benchmark::State& st) {
  const Scale s = scale_of(int(st.range(0)));
  const int B = 256, in = s.agents * (s.obs + s.act);
  rl::Mlp critic(rl::MlpShape{in, {64, 64}, 1}, B), tcritic(critic.shape(), B);
  rl::Mlp actor(rl::MlpShape{s.obs, {64, 64}, s.act}, B), tactor(actor.shape(), B);
  sim::Rng rng(1);
  critic.init(rng);
  actor.init(rng);
  tcritic.copy_params_from(critic);
  tactor.copy_params_from(actor);
  rl::AdamConfig cc;
  cc.lr = 1e-3f;
  rl::AdamConfig ac;
  ac.lr = 1e-4f;
  rl::Adam copt(critic.num_params(), cc), aopt(actor.num_params(), ac);
  const auto x = random_vec(size_t(B) * in, 2), o = random_vec(size_t(B) * s.obs, 3),
             d = random_vec(B, 4), da = random_vec(size_t(B) * s.act, 5);
  for (auto _ : st) {
    benchmark::DoNotOptimize(tactor.forward(o.data(), B));
    benchmark::DoNotOptimize(tcritic.forward(x.data(), B));
    critic.zero_grad();
    critic.forward(x.data(), B);
    critic.backward(d.data(), B, true, false);
    copt.step(critic.params(), critic.grads());
    actor.zero_grad();
    actor.forward(o.data(), B);
    critic.forward(x.data(), B);
    // dQ/d(a_i) only: this agent's action block of the critic input.
    benchmark::DoNotOptimize(critic.input_grad_range(d.data(), B, in - s.act, s.act));
    actor.backward(da.data(), B, true, false);
    aopt.step(actor.params(), actor.grads());
    tcritic.soft_update_from(critic, 0.01f);
    tactor.soft_update_from(actor, 0.01f);
  }
  st.counters["team_updates/s"] =
      benchmark::Counter(double(st.iterations()) / s.agents, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AgentUpdate)->Arg(7)->Arg(10)->Unit(benchmark::kMicrosecond);

long rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string k;
  long v = 0;
  while (f >> k) {
    if (k == "VmRSS:") {
      f >> v;
      return v;
    }
  }
  return 0;
}

// PER sample at batch 256 from a full 5e5-slot 10v10 buffer (n = 3).
void BM_PerSample(benchmark::State& st) {
  const Scale s = scale_of(int(st.range(0)));
  rl::ReplayConfig cfg;
  cfg.capacity = 500000;
  for (int a = 0; a < s.agents; ++a) cfg.agents.push_back(rl::AgentSpec{s.obs, 2, {11, 12, s.agents + 1}});
  const long rss0 = rss_kb();
  auto rb = std::make_unique<rl::PrioritizedReplay>(cfg);
  const long rss1 = rss_kb();
  const auto obs = random_vec(rb->total_obs(), 1), act = random_vec(rb->total_act(), 2),
             rew = random_vec(size_t(s.agents), 3);
  for (size_t i = 0; i < cfg.capacity + 1000; ++i)
    rb->add(0, obs.data(), act.data(), rew.data(), false, (i % 13000) == 12999, obs.data());
  const int B = 256;
  rl::ReplayBatchStorage batch(B, rb->total_obs(), rb->total_act(), rb->num_agents());
  std::vector<float> td(B, 0.5f);
  sim::Rng rng(7);
  for (auto _ : st) {
    rb->sample(B, 0.4, rng, batch.view());
    rb->update_priorities(batch.indices.data(), td.data(), B);
  }
  st.counters["buffer_MB"] = double(rb->memory_bytes()) / 1e6;
  st.counters["rss_growth_MB"] = double(rss1 - rss0) / 1e3;
}
BENCHMARK(BM_PerSample)->Arg(10)->Unit(benchmark::kMicrosecond)->Iterations(2000);

}  // namespace
