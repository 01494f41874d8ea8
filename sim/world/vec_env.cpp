// sim/world/vec_env.cpp — E independent arenas stepped over caller-owned buffers
// (PufferLib style). Under AutoReset env k's episode e is seeded
// mix_seed(mix_seed(seed, k), e), so results depend on (scenario, seed,
// num_envs) only; under ByCaller the caller names every episode's seed. The envs are split
// into fixed contiguous ranges, one per pool worker; every env is created and
// touched by exactly one thread (with VecEnvOptions::steal, step() may move an
// env another thread has not started, never two threads at once) and envs
// share nothing, so the bytes are identical for any thread count and for
// step() versus run_steps().
#include "sim/world/vec_env.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>

#include "sim/world/cpu_pause.h"


namespace skyisle::sim {

namespace {

// Everything of one env, allocated by the worker that owns it (its Box2D world
// and scratch come from that thread's malloc arena) and aligned to its own
// cache lines so neighbouring envs of different workers never share one.
struct alignas(64) EnvSlot {
  explicit EnvSlot(const Scenario& s) : arena(s), actions(size_t(arena.num_uavs())) {}
  Arena arena;
  uint64_t episode = 0;
  uint64_t base_seed = 0;  // episode e is seeded mix_seed(base_seed, e) under AutoReset
  bool running = false;  // ByCaller: between start() and the episode's end
  EpisodeMetrics last[2];
  std::vector<UavAction> actions;  // run_steps scratch, one step of this env
};

// A FIFO of env ids with room for every env (an id is in at most one queue at
// a time), each entry stamped with when it was queued; the lock is held for a
// few loads and stores, and size() is readable without it.
class alignas(64) IdQueue {
 public:
  using Clock = std::chrono::steady_clock;
  void init(int capacity) {
    ids_.assign(size_t(capacity), 0);
    stamps_.assign(size_t(capacity), Clock::time_point{});
  }
  void push(int k) {
    std::lock_guard<std::mutex> lk(mu_);
    const size_t at = (head_ + size_t(n_)) % ids_.size();
    ids_[at] = k;
    stamps_[at] = Clock::now();
    ++n_;
    count_.store(n_, std::memory_order_seq_cst);
  }
  // Pops the oldest id if there is one (and, with a non-zero min_age, only if
  // it has waited at least that long).
  bool pop(int& k, Clock::duration min_age = {}) {
    if (count_.load(std::memory_order_acquire) == 0) return false;
    std::lock_guard<std::mutex> lk(mu_);
    if (n_ == 0) return false;
    if (min_age.count() > 0 && Clock::now() - stamps_[head_] < min_age) return false;
    k = ids_[head_];
    head_ = (head_ + 1) % ids_.size();
    --n_;
    count_.store(n_, std::memory_order_seq_cst);
    return true;
  }
  int size() const { return count_.load(std::memory_order_acquire); }
  std::atomic<int>& count() { return count_; }

 private:
  std::mutex mu_;
  std::vector<int> ids_;
  std::vector<Clock::time_point> stamps_;
  size_t head_ = 0;
  int n_ = 0;
  std::atomic<int> count_{0};
};

// How long a queued env waits for its own worker before another thread may
// step it: long enough that the caller, back from Python with a few more
// sends, reaches its own envs first (an env that changes core loses its
// cache), short against any policy worth waiting for.
constexpr auto kAsyncStealDelay = std::chrono::microseconds(20);
constexpr int kAsyncSpins = 2000;        // pauses before the clock is read
constexpr int kAsyncPausesPerCheck = 64;

// The state of send()/recv(). Sends, the in-flight flags and `serving` are the
// caller's; the queues and atomics are shared with the serving workers.
struct AsyncState {
  std::unique_ptr<IdQueue[]> ready;  // per env-owning worker: its envs, sent and not started
  IdQueue done;                      // envs whose step is finished, in that order
  std::vector<int> owner;            // env -> worker owning it
  std::vector<uint8_t> flying;       // caller only: sent, not yet received
  int in_flight = 0;                 // caller only
  bool serving = false;              // caller only: workers are in serve()
  alignas(64) std::atomic<uint32_t> sends{0};  // bumped per send(): idle workers wait on it
  alignas(64) std::atomic<int> sleepers{0};     // workers asleep on `sends`
  alignas(64) std::atomic<bool> caller_asleep{false};
  std::atomic<bool> stop{false};
  std::mutex error_mu;
  std::exception_ptr error;
};

}  // namespace

struct VecEnv::Impl {
  std::vector<std::unique_ptr<EnvSlot>> envs;
  std::vector<int> offsets, sizes;             // per slot, inside one env block
  int stride = 0, n_uavs = 0, n_red = 0;
  uint64_t seed = 0;
  VecEnvBuffers buf;
  std::unique_ptr<WorkerPool> own_pool;
  WorkerPool* pool = nullptr;
  Episodes episodes = Episodes::AutoReset;
  int workers = 1;  // workers of the pool that own envs
  bool steal = false;
  AsyncState async;
  std::function<void(int)> serve_fn;  // what the workers run while serving send()

  int E() const { return int(envs.size()); }
  int begin(int w) const { return int(int64_t(E()) * w / workers); }
  int end(int w) const { return int(int64_t(E()) * (w + 1) / workers); }
  // Runs f(w) for each env-owning worker w: on the caller's thread when there
  // is one (no hand-off), else on the pool with the others idle.
  template <typename F>
  void on_workers(F&& f) {
    if (workers == 1) {
      f(0);
      return;
    }
    pool->for_each_worker([&](int w) {
      if (w < workers) f(w);
    });
  }
  uint64_t auto_seed(int k) const {
    return mix_seed(envs[size_t(k)]->base_seed, envs[size_t(k)]->episode);
  }
  void write_obs(int k) { write_obs_to(k, buf.obs); }
  void write_obs_to(int k, float* out) {
    const Arena& a = envs[size_t(k)]->arena;
    float* base = out + size_t(k) * size_t(stride);
    for (int s = 0; s < n_uavs; ++s) {
      const int t = s < n_red ? 0 : 1;
      a.observe(t, t == 0 ? s : s - n_red, base + offsets[size_t(s)]);
    }
  }
  void reset_env(int k, uint64_t episode_seed) {
    EnvSlot& e = *envs[size_t(k)];
    e.running = true;
    e.arena.reset(episode_seed);
    if (buf.obs) write_obs(k);
  }
  void step_env(int k, std::span<const UavAction> actions) {
    EnvSlot& e = *envs[size_t(k)];
    if (!e.running) return;
    e.arena.step(actions);
    const WorldState& ws = e.arena.state();
    if (buf.rewards)
      std::copy(ws.reward.begin(), ws.reward.end(), buf.rewards + size_t(k) * size_t(n_uavs));
    if (buf.terminated) buf.terminated[k] = ws.terminated ? 1 : 0;
    if (buf.truncated) buf.truncated[k] = ws.truncated ? 1 : 0;
    if (ws.done()) {
      e.last[0] = e.arena.metrics(0);
      e.last[1] = e.arena.metrics(1);
      e.episode++;
      if (episodes == Episodes::AutoReset) {
        if (buf.final_obs) write_obs_to(k, buf.final_obs);
        reset_env(k, auto_seed(k));  // the obs written is the new episode's first
      }
      else
        e.running = false;  // ByCaller: the arena keeps the final state
    } else if (buf.obs) {
      write_obs(k);
    }
  }
  // --- send / recv -------------------------------------------------------------
  // Worker w's next env: its own first, then (once waited kAsyncStealDelay)
  // another worker's, so a late owner never holds an env up for long.
  bool take(int w, int& k) {
    if (w < workers && async.ready[size_t(w)].pop(k)) return true;
    for (int q = 1; q <= workers; ++q) {
      const int o = (w + q) % workers;
      if (o == w) continue;
      if (async.ready[size_t(o)].pop(k, kAsyncStealDelay)) return true;
    }
    return false;
  }
  void step_sent(int k) {
    try {
      step_env(k, envs[size_t(k)]->actions);
    } catch (...) {
      std::lock_guard<std::mutex> lk(async.error_mu);
      if (!async.error) async.error = std::current_exception();
    }
    async.done.push(k);  // its lock publishes the env's rows to the caller
    if (async.caller_asleep.load(std::memory_order_seq_cst)) async.done.count().notify_all();
  }
  // Worker w (>= 1) while serving: steps what is queued; idle, it spins for the
  // pool's spin_us (offering the core now and then), then sleeps until a send.
  void serve(int w) {
    using Clock = std::chrono::steady_clock;
    for (;;) {
      const uint32_t seen = async.sends.load(std::memory_order_seq_cst);
      if (async.stop.load(std::memory_order_seq_cst)) return;
      int k;
      if (take(w, k)) {
        step_sent(k);
        continue;
      }
      // Nothing to take: wait for the next send, or for a queued env of
      // another worker to come of stealing age.
      bool woke = false;
      for (int i = 0; i < kAsyncSpins && !woke; ++i) {
        cpu_pause();
        woke = async.sends.load(std::memory_order_acquire) != seen;
      }
      if (woke) continue;
      const auto until = Clock::now() + std::chrono::microseconds(pool->spin_us());
      bool others_queued = false;
      while (!woke && !others_queued && Clock::now() < until) {
        for (int i = 0; i < kAsyncPausesPerCheck && !woke; ++i) {
          cpu_pause();
          woke = async.sends.load(std::memory_order_acquire) != seen;
        }
        for (int o = 0; o < workers && !others_queued; ++o) others_queued = async.ready[size_t(o)].size() > 0;
        if (!woke) std::this_thread::yield();
      }
      if (woke || others_queued) continue;
      async.sleepers.fetch_add(1, std::memory_order_seq_cst);
      if (async.sends.load(std::memory_order_seq_cst) == seen) async.sends.wait(seen, std::memory_order_seq_cst);
      async.sleepers.fetch_sub(1, std::memory_order_seq_cst);
    }
  }
  void start_serving() {
    if (async.serving || workers == 1) return;
    async.stop.store(false, std::memory_order_seq_cst);
    serve_fn = [this](int w) {
      if (w < workers) serve(w);
    };
    pool->start_background(serve_fn);
    async.serving = true;
  }
  void wake_workers() {
    async.sends.fetch_add(1, std::memory_order_seq_cst);
    if (async.sleepers.load(std::memory_order_seq_cst) > 0) async.sends.notify_all();
  }
  // Waits until `need` envs are in the done queue, stepping queued envs itself meanwhile.
  void wait_done(int need) {
    using Clock = std::chrono::steady_clock;
    while (async.done.size() < need) {
      int k;
      if (take(0, k)) {
        step_sent(k);
        continue;
      }
      int spins = 0;
      const auto until = Clock::now() + std::chrono::microseconds(std::max(pool->spin_us(), 50));
      bool queued = false;
      while (async.done.size() < need && !queued) {
        cpu_pause();
        if (++spins % kAsyncPausesPerCheck == 0) {
          for (int o = 0; o < workers && !queued; ++o) queued = async.ready[size_t(o)].size() > 0;
          if (spins > kAsyncSpins && Clock::now() >= until) break;
        }
      }
      if (queued || async.done.size() >= need) continue;
      async.caller_asleep.store(true, std::memory_order_seq_cst);
      const int c = async.done.count().load(std::memory_order_seq_cst);
      if (c < need) async.done.count().wait(c, std::memory_order_seq_cst);
      async.caller_asleep.store(false, std::memory_order_seq_cst);
    }
  }
  // Back to synchronous use: every env in flight finishes (and is dropped from
  // the done queue), then the workers leave serve().
  void stop_serving() {
    if (async.in_flight > 0) {
      wait_done(async.in_flight);
      int k;
      while (async.done.pop(k)) async.flying[size_t(k)] = 0;
      async.in_flight = 0;
    }
    if (async.serving) {
      async.stop.store(true, std::memory_order_seq_cst);
      async.sends.fetch_add(1, std::memory_order_seq_cst);
      async.sends.notify_all();
      async.serving = false;
      pool->join_background();
    }
    std::exception_ptr e;
    {
      std::lock_guard<std::mutex> lk(async.error_mu);
      std::swap(e, async.error);
    }
    if (e) std::rethrow_exception(e);
  }
  void refuse_in_flight(const char* what) const {
    if (async.in_flight > 0)
      throw std::logic_error(std::string("VecEnv::") + what + ": " + std::to_string(async.in_flight) +
                             " envs sent and not received (recv() them first)");
  }

  void init(const Scenario& s, int num_envs, uint64_t sd, const VecEnvOptions& opt) {
    if (num_envs < 1)
      throw std::invalid_argument("VecEnv: num_envs must be >= 1, got " + std::to_string(num_envs));
    if (opt.workers < 0)
      throw std::invalid_argument("VecEnv: workers must be >= 0, got " + std::to_string(opt.workers));
    seed = sd;
    episodes = opt.episodes;
    steal = opt.steal;
    workers = std::min(opt.workers > 0 ? opt.workers : pool->size(), pool->size());
    envs.resize(size_t(num_envs));
    // Each worker builds its own envs (first touch on the thread that steps them).
    on_workers([&](int w) {
      for (int k = begin(w); k < end(w); ++k) {
        envs[size_t(k)] = std::make_unique<EnvSlot>(s);
        envs[size_t(k)]->running = episodes == Episodes::AutoReset;
        envs[size_t(k)]->base_seed = mix_seed(seed, uint64_t(k));
      }
    });
    async.ready = std::make_unique<IdQueue[]>(size_t(workers));
    for (int w = 0; w < workers; ++w) async.ready[size_t(w)].init(num_envs);
    async.done.init(num_envs);
    async.owner.resize(size_t(num_envs));
    for (int w = 0; w < workers; ++w)
      for (int k = begin(w); k < end(w); ++k) async.owner[size_t(k)] = w;
    async.flying.assign(size_t(num_envs), 0);
    const Arena& a = envs[0]->arena;
    n_uavs = a.num_uavs();
    n_red = a.team_size(0);
    for (int slot = 0; slot < n_uavs; ++slot) {
      const int t = slot < n_red ? 0 : 1;
      offsets.push_back(stride);
      sizes.push_back(a.obs_size(t, t == 0 ? slot : slot - n_red));
      stride += sizes.back();
    }
  }
};

VecEnv::VecEnv(const Scenario& s, int num_envs, uint64_t seed, int threads)
    : impl_(std::make_unique<Impl>()) {
  impl_->own_pool = std::make_unique<WorkerPool>(std::clamp(threads, 1, std::max(1, num_envs)));
  impl_->pool = impl_->own_pool.get();
  impl_->init(s, num_envs, seed, {});
}

VecEnv::VecEnv(const Scenario& s, int num_envs, uint64_t seed, WorkerPool& pool, const VecEnvOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->pool = &pool;
  impl_->init(s, num_envs, seed, options);
}

VecEnv::~VecEnv() {
  if (!impl_) return;
  // Each worker frees the envs it allocated.
  Impl& m = *impl_;
  try {
    m.stop_serving();
  } catch (...) {
    // An env's error while being dropped: nobody is left to receive it.
  }
  m.on_workers([&](int w) {
    for (int k = m.begin(w); k < m.end(w); ++k) m.envs[size_t(k)].reset();
  });
}

int VecEnv::num_envs() const { return impl_->E(); }
int VecEnv::num_uavs() const { return impl_->n_uavs; }
int VecEnv::obs_stride() const { return impl_->stride; }
int VecEnv::obs_offset(int slot) const { return impl_->offsets.at(size_t(slot)); }
int VecEnv::obs_size(int slot) const { return impl_->sizes.at(size_t(slot)); }
int VecEnv::threads() const { return std::min(impl_->workers, impl_->E()); }
int VecEnv::env_begin(int w) const { return impl_->begin(w); }
int VecEnv::env_end(int w) const { return impl_->end(w); }
WorkerPool& VecEnv::pool() { return *impl_->pool; }
void VecEnv::bind(const VecEnvBuffers& b) { impl_->buf = b; }

void VecEnv::reset(std::span<const uint64_t> env_seeds) {
  Impl& m = *impl_;
  if (env_seeds.size() != size_t(m.E()))
    throw std::invalid_argument("VecEnv::reset: " + std::to_string(env_seeds.size()) + " env seeds for " +
                                std::to_string(m.E()) + " envs");
  for (int k = 0; k < m.E(); ++k) m.envs[size_t(k)]->base_seed = env_seeds[size_t(k)];
  reset();
}

uint64_t VecEnv::env_seed(int k) const { return impl_->envs.at(size_t(k))->base_seed; }

void VecEnv::reset() {
  Impl& m = *impl_;
  m.stop_serving();
  m.on_workers([&](int w) {
    for (int k = m.begin(w); k < m.end(w); ++k) {
      EnvSlot& e = *m.envs[size_t(k)];
      e.episode = 0;
      if (m.episodes == Episodes::AutoReset)
        m.reset_env(k, m.auto_seed(k));
      else
        e.running = false;
    }
  });
}

// On the caller's thread, not env k's worker: the caller must not be stepping
// (the same rule as for arena(k)).
void VecEnv::start(int k, uint64_t seed) {
  Impl& m = *impl_;
  if (m.episodes != Episodes::ByCaller)
    throw std::logic_error("VecEnv::start: only for Episodes::ByCaller (AutoReset envs reset themselves)");
  if (k < 0 || k >= m.E())
    throw std::out_of_range("VecEnv::start: env " + std::to_string(k) + " of " + std::to_string(m.E()));
  m.stop_serving();
  m.reset_env(k, seed);
}

bool VecEnv::running(int k) const { return impl_->envs.at(size_t(k))->running; }

void VecEnv::step(std::span<const UavAction> actions) {
  Impl& m = *impl_;
  const size_t n = size_t(m.n_uavs);
  const size_t need = size_t(m.E()) * n;
  if (actions.size() < need)
    throw std::invalid_argument("VecEnv::step: " + std::to_string(actions.size()) +
                                " actions, need " + std::to_string(need));
  m.refuse_in_flight("step");
  m.stop_serving();
  if (m.steal && m.workers > 1) {
    m.pool->for_each_task_stealing(m.E(), m.workers,
                                   [&](int k) { m.step_env(k, actions.subspan(size_t(k) * n, n)); });
    return;
  }
  m.on_workers([&](int w) {
    for (int k = m.begin(w); k < m.end(w); ++k) m.step_env(k, actions.subspan(size_t(k) * n, n));
  });
}

void VecEnv::step_env(int k, std::span<const UavAction> actions) {
  Impl& m = *impl_;
  if (k < 0 || k >= m.E())
    throw std::out_of_range("VecEnv::step_env: env " + std::to_string(k) + " of " + std::to_string(m.E()));
  if (actions.size() < size_t(m.n_uavs))
    throw std::invalid_argument("VecEnv::step_env: " + std::to_string(actions.size()) + " actions, need " +
                                std::to_string(m.n_uavs));
  m.step_env(k, actions.first(size_t(m.n_uavs)));
}

void VecEnv::run_steps_impl(int steps, ActFn act, void* act_ctx, AfterFn after, void* after_ctx) {
  if (steps <= 0) return;
  Impl& m = *impl_;
  m.refuse_in_flight("run_steps");
  m.stop_serving();
  m.on_workers([&](int w) {
    // Env by env: one Box2D world stays hot in cache for the whole batch.
    for (int k = m.begin(w); k < m.end(w); ++k) {
      EnvSlot& e = *m.envs[size_t(k)];
      const std::span<UavAction> out(e.actions);
      for (int i = 0; i < steps && e.running; ++i) {
        std::fill(out.begin(), out.end(), UavAction{});
        act(act_ctx, k, i, out);
        m.step_env(k, out);
        after(after_ctx, k, i);
      }
    }
  });
}

void VecEnv::send(std::span<const int> env_ids, std::span<const UavAction> actions) {
  Impl& m = *impl_;
  const size_t n = size_t(m.n_uavs);
  if (actions.size() < env_ids.size() * n)
    throw std::invalid_argument("VecEnv::send: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(env_ids.size()) + " envs, need " +
                                std::to_string(env_ids.size() * n));
  // Every id is checked before any env is queued, so a refused send changes nothing.
  for (size_t i = 0; i < env_ids.size(); ++i) {
    const int k = env_ids[i];
    if (k < 0 || k >= m.E())
      throw std::out_of_range("VecEnv::send: env id " + std::to_string(k) + " outside 0.." +
                              std::to_string(m.E() - 1));
    if (m.async.flying[size_t(k)])
      throw std::logic_error("VecEnv::send: env " + std::to_string(k) +
                             " was sent and not received yet (recv() it first)");
    for (size_t j = 0; j < i; ++j)
      if (env_ids[j] == k)
        throw std::invalid_argument("VecEnv::send: env id " + std::to_string(k) + " given twice");
  }
  m.start_serving();
  for (size_t i = 0; i < env_ids.size(); ++i) {
    const int k = env_ids[i];
    std::copy_n(actions.begin() + std::ptrdiff_t(i * n), n, m.envs[size_t(k)]->actions.begin());
    m.async.flying[size_t(k)] = 1;
    ++m.async.in_flight;
    m.async.ready[size_t(m.async.owner[size_t(k)])].push(k);
  }
  m.wake_workers();
}

int VecEnv::recv(int min_envs, std::span<int> out) {
  Impl& m = *impl_;
  if (out.empty()) throw std::invalid_argument("VecEnv::recv: no room for env ids");
  const int need = std::clamp(min_envs, 0, std::min(m.async.in_flight, int(out.size())));
  m.wait_done(need);
  int n = 0;
  int k;
  while (n < int(out.size()) && m.async.done.pop(k)) {
    out[size_t(n++)] = k;
    m.async.flying[size_t(k)] = 0;
    --m.async.in_flight;
  }
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lk(m.async.error_mu);
    std::swap(e, m.async.error);
  }
  if (e) std::rethrow_exception(e);
  return n;
}

int VecEnv::in_flight() const { return impl_->async.in_flight; }

Arena& VecEnv::arena(int k) { return impl_->envs.at(size_t(k))->arena; }
const Arena& VecEnv::arena(int k) const { return impl_->envs.at(size_t(k))->arena; }
const EpisodeMetrics& VecEnv::last_metrics(int k, int team) const {
  return impl_->envs.at(size_t(k))->last[team];
}

}  // namespace skyisle::sim
