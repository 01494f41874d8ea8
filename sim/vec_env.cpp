// sim/vec_env.cpp — E independent arenas stepped over caller-owned buffers
// (PufferLib style). Env k's episode e is seeded mix_seed(mix_seed(seed, k), e),
// so results depend on (scenario, seed, num_envs) only. With threads > 1 a
// persistent pool (created once, woken per call) splits the envs into fixed
// contiguous ranges; every env is touched by exactly one thread per call and
// envs share nothing, so the bytes are identical to threads = 1.
#include "sim/vec_env.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace skyisle::sim {

struct VecEnv::Impl {
  std::vector<Arena> arenas;
  std::vector<uint64_t> episode;               // episode index per env
  std::vector<EpisodeMetrics> last[2];
  std::vector<int> offsets, sizes;             // per slot, inside one env block
  int stride = 0, n_uavs = 0;
  uint64_t seed = 0;
  VecEnvBuffers buf;
  bool bound = false;

  // Pool: worker w (1..T-1) runs env range w; the caller runs range 0.
  int threads = 1;
  std::vector<std::thread> workers;
  std::mutex mu;
  std::condition_variable cv_go, cv_done;
  // Atomics so both sides can spin briefly before blocking: one env step is
  // ~10 us, less than a futex wake-up on a busy machine.
  std::atomic<uint64_t> generation{0};
  std::atomic<int> pending{0};
  std::atomic<bool> quit{false};
  static constexpr int kSpins = 4000;
  enum class Job { Reset, Step } job = Job::Step;
  std::span<const UavAction> actions;

  uint64_t env_seed(int k) const { return mix_seed(mix_seed(seed, uint64_t(k)), episode[size_t(k)]); }
  void range(int part, int* lo, int* hi) const {
    const int E = int(arenas.size());
    *lo = int(int64_t(E) * part / threads);
    *hi = int(int64_t(E) * (part + 1) / threads);
  }
  void write_obs(int k) {
    Arena& a = arenas[size_t(k)];
    float* base = buf.obs + size_t(k) * size_t(stride);
    for (int s = 0; s < n_uavs; ++s) {
      const int t = s < a.team_size(0) ? 0 : 1;
      const int u = t == 0 ? s : s - a.team_size(0);
      a.observe(t, u, base + offsets[size_t(s)]);
    }
  }
  void reset_env(int k) {
    arenas[size_t(k)].reset(env_seed(k));
    if (buf.obs) write_obs(k);
  }
  void step_env(int k) {
    Arena& a = arenas[size_t(k)];
    a.step(actions.subspan(size_t(k) * size_t(n_uavs), size_t(n_uavs)));
    const WorldState& ws = a.state();
    if (buf.rewards)
      std::copy(ws.reward.begin(), ws.reward.end(), buf.rewards + size_t(k) * size_t(n_uavs));
    if (buf.terminated) buf.terminated[k] = ws.terminated ? 1 : 0;
    if (buf.truncated) buf.truncated[k] = ws.truncated ? 1 : 0;
    if (ws.done()) {
      last[0][size_t(k)] = a.metrics(0);
      last[1][size_t(k)] = a.metrics(1);
      episode[size_t(k)]++;
      reset_env(k);  // auto-reset: the obs written is the new episode's first
    } else if (buf.obs) {
      write_obs(k);
    }
  }
  void run_part(int part) {
    int lo, hi;
    range(part, &lo, &hi);
    for (int k = lo; k < hi; ++k) {
      if (job == Job::Reset) reset_env(k);
      else step_env(k);
    }
  }
  void worker(int part) {
    uint64_t seen = 0;
    for (;;) {
      for (int i = 0; i < kSpins && generation.load(std::memory_order_acquire) == seen && !quit; ++i) {
      }
      if (generation.load(std::memory_order_acquire) == seen && !quit) {
        std::unique_lock<std::mutex> lk(mu);
        cv_go.wait(lk, [&] { return quit || generation.load() != seen; });
      }
      if (quit) return;
      seen = generation.load(std::memory_order_acquire);
      run_part(part);
      if (pending.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lk(mu);
        cv_done.notify_one();
      }
    }
  }
  void run(Job j) {
    job = j;
    if (threads == 1) {
      run_part(0);
      return;
    }
    pending.store(threads - 1, std::memory_order_release);
    {
      std::lock_guard<std::mutex> lk(mu);  // pairs with the workers' cv wait
      generation.fetch_add(1, std::memory_order_acq_rel);
    }
    cv_go.notify_all();
    run_part(0);
    for (int i = 0; i < kSpins && pending.load(std::memory_order_acquire) != 0; ++i) {
    }
    if (pending.load(std::memory_order_acquire) != 0) {
      std::unique_lock<std::mutex> lk(mu);
      cv_done.wait(lk, [&] { return pending.load() == 0; });
    }
  }
};

VecEnv::VecEnv(const Scenario& s, int num_envs, uint64_t seed, int threads) : impl_(new Impl) {
  if (num_envs < 1) {
    delete impl_;
    throw std::invalid_argument("VecEnv: num_envs must be >= 1, got " + std::to_string(num_envs));
  }
  Impl& m = *impl_;
  try {
    m.seed = seed;
    m.arenas.reserve(size_t(num_envs));
    for (int k = 0; k < num_envs; ++k) m.arenas.emplace_back(s);
    m.episode.assign(size_t(num_envs), 0);
    m.last[0].assign(size_t(num_envs), EpisodeMetrics{});
    m.last[1].assign(size_t(num_envs), EpisodeMetrics{});
    const Arena& a = m.arenas[0];
    m.n_uavs = a.num_uavs();
    for (int slot = 0; slot < m.n_uavs; ++slot) {
      const int t = slot < a.team_size(0) ? 0 : 1;
      const int u = t == 0 ? slot : slot - a.team_size(0);
      m.offsets.push_back(m.stride);
      m.sizes.push_back(a.obs_size(t, u));
      m.stride += m.sizes.back();
    }
    m.threads = std::clamp(threads, 1, num_envs);
    for (int w = 1; w < m.threads; ++w) m.workers.emplace_back([this, w] { impl_->worker(w); });
  } catch (...) {
    delete impl_;
    throw;
  }
}

VecEnv::~VecEnv() {
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    impl_->quit.store(true);
  }
  impl_->cv_go.notify_all();
  for (auto& t : impl_->workers) t.join();
  delete impl_;
}

int VecEnv::num_envs() const { return int(impl_->arenas.size()); }
int VecEnv::num_uavs() const { return impl_->n_uavs; }
int VecEnv::obs_stride() const { return impl_->stride; }
int VecEnv::obs_offset(int slot) const { return impl_->offsets.at(size_t(slot)); }
int VecEnv::obs_size(int slot) const { return impl_->sizes.at(size_t(slot)); }
void VecEnv::bind(const VecEnvBuffers& b) {
  impl_->buf = b;
  impl_->bound = true;
}
void VecEnv::reset() {
  std::fill(impl_->episode.begin(), impl_->episode.end(), 0);
  impl_->run(Impl::Job::Reset);
}
void VecEnv::step(std::span<const UavAction> actions) {
  const size_t need = size_t(num_envs()) * size_t(impl_->n_uavs);
  if (actions.size() < need)
    throw std::invalid_argument("VecEnv::step: " + std::to_string(actions.size()) +
                                " actions, need " + std::to_string(need));
  impl_->actions = actions;
  impl_->run(Impl::Job::Step);
}
Arena& VecEnv::arena(int k) { return impl_->arenas.at(size_t(k)); }
const Arena& VecEnv::arena(int k) const { return impl_->arenas.at(size_t(k)); }
const EpisodeMetrics& VecEnv::last_metrics(int k, int team) const {
  return impl_->last[team].at(size_t(k));
}

}  // namespace skyisle::sim
