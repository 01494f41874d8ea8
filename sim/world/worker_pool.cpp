// sim/world/worker_pool.cpp — see worker_pool.h.
#include "sim/world/worker_pool.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include "sim/world/cpu_pause.h"


namespace skyisle::sim {

namespace {
// Spin iterations before sleeping: ~10-20 us of pause instructions, enough to
// catch the next batch of a busy loop without burning a shared core for long.
constexpr int kSpins = 2000;
// With WorkerPoolOptions::spin_us, the clock is read (and the core offered to
// other runnable threads) once per this many pauses.
constexpr int kPausesPerYield = 64;
}  // namespace

WorkerPool::WorkerPool(int threads, const WorkerPoolOptions& options)
    : threads_(threads < 1 ? 1 : threads),
      spin_us_(options.spin_us < 0 ? 0 : options.spin_us),
      steal_capacity_(options.steal_capacity < 0 ? 0 : options.steal_capacity) {
  if (steal_capacity_ > 0) {
    claims_ = std::make_unique<std::atomic<uint32_t>[]>(size_t(steal_capacity_));
    for (int t = 0; t < steal_capacity_; ++t) claims_[size_t(t)].store(0, std::memory_order_relaxed);
  }
  workers_.reserve(size_t(threads_ - 1));
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true, std::memory_order_release);
  generation_.store(next_generation(false), std::memory_order_release);
  generation_.notify_all();
  for (auto& t : workers_) t.join();
}

// The first exception a task threw during the job just finished, rethrown on the caller.
void WorkerPool::rethrow_worker_error() {
  if (!error_) return;
  auto e = error_;
  error_ = nullptr;
  std::rethrow_exception(e);
}

uint32_t WorkerPool::next_generation(bool stealable) {
  ++jobs_;
  if (jobs_ == 0 || 2 * jobs_ == 0) jobs_ = 1;  // never 0: 0 marks a taken claim
  return 2 * jobs_ + (stealable ? 1u : 0u);
}

void WorkerPool::run_share(int w) {
  if (per_worker_) {
    try {
      fn_(ctx_, w);
    } catch (...) {
      std::lock_guard<std::mutex> lk(error_mu_);
      if (!error_) error_ = std::current_exception();
    }
    return;
  }
  for (int t = w; t < n_; t += threads_) {
    try {
      fn_(ctx_, t);
    } catch (...) {
      std::lock_guard<std::mutex> lk(error_mu_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

// Waits until generation_ differs from `seen`: kSpins pauses, then (spin_us)
// pauses and yields until spin_us have passed, then the futex.
uint32_t WorkerPool::wait_for_job(uint32_t seen) const {
  uint32_t g = generation_.load(std::memory_order_acquire);
  for (int i = 0; i < kSpins && g == seen; ++i) {
    cpu_pause();
    g = generation_.load(std::memory_order_acquire);
  }
  if (g == seen && spin_us_ > 0) {
    using Clock = std::chrono::steady_clock;
    const auto until = Clock::now() + std::chrono::microseconds(spin_us_);
    while (g == seen) {
      for (int i = 0; i < kPausesPerYield && g == seen; ++i) {
        cpu_pause();
        g = generation_.load(std::memory_order_acquire);
      }
      if (g != seen || Clock::now() >= until) break;
      std::this_thread::yield();
      g = generation_.load(std::memory_order_acquire);
    }
  }
  while (g == seen) {
    generation_.wait(seen, std::memory_order_acquire);
    g = generation_.load(std::memory_order_acquire);
  }
  return g;
}

void WorkerPool::worker_loop(int w) {
  uint32_t seen = 0;
  for (;;) {
    const uint32_t g = wait_for_job(seen);
    seen = g;
    if (stop_.load(std::memory_order_acquire)) return;
    if (g & 1u) {
      // Stealable: no acknowledgement; the caller waits for the tasks only.
      steal_tasks(w, g);
      continue;
    }
    run_share(w);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

void WorkerPool::refuse_during_background() const {
  if (background_)
    throw std::logic_error("WorkerPool: a job was started while a background job runs (join_background first)");
}

// Waits for the workers of the current non-stealable job: a short spin, then the futex.
void WorkerPool::wait_pending() {
  int left = pending_.load(std::memory_order_acquire);
  for (int i = 0; i < kSpins && left != 0; ++i) {
    cpu_pause();
    left = pending_.load(std::memory_order_acquire);
  }
  while (left != 0) {
    pending_.wait(left, std::memory_order_acquire);
    left = pending_.load(std::memory_order_acquire);
  }
}

void WorkerPool::run(int n, bool per_worker, Trampoline fn, void* ctx) {
  if (n <= 0) return;
  refuse_during_background();
  fn_ = fn;
  ctx_ = ctx;
  n_ = n;
  per_worker_ = per_worker;
  error_ = nullptr;
  if (threads_ == 1 || (!per_worker && n == 1)) {
    // Same assignment rule as the threaded path would give task 0 .. n-1 in order.
    for (int t = 0; t < n; ++t) fn_(ctx_, t);
    return;
  }
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  generation_.store(next_generation(false), std::memory_order_release);  // publishes the job
  generation_.notify_all();
  run_share(0);
  wait_pending();
  rethrow_worker_error();
}

// A per-worker job without the caller's share and without the wait: workers
// 1.. run fn and acknowledge through pending_ as for any job.
void WorkerPool::start_background_impl(Trampoline fn, void* ctx) {
  refuse_during_background();
  if (threads_ == 1) return;  // nobody to run it: the caller does all the work itself
  fn_ = fn;
  ctx_ = ctx;
  n_ = threads_;
  per_worker_ = true;
  error_ = nullptr;
  background_ = true;
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  generation_.store(next_generation(false), std::memory_order_release);
  generation_.notify_all();
}

void WorkerPool::join_background() {
  if (!background_) return;
  background_ = false;
  wait_pending();
  rethrow_worker_error();
}

void WorkerPool::run_task(int t) {
  const int n = steal_n_.load(std::memory_order_relaxed);  // this job's until its last task is done
  try {
    fn_(ctx_, t);
  } catch (...) {
    std::lock_guard<std::mutex> lk(error_mu_);
    if (!error_) error_ = std::current_exception();
  }
  if (tasks_done_.fetch_add(1, std::memory_order_acq_rel) + 1 == n) tasks_done_.notify_one();
}

// Own range first, in order; then the other ranges from their ends (away from
// where their owners are working). A claim succeeds only while job `gen` is
// open, so a worker that woke for a finished job does nothing.
void WorkerPool::steal_tasks(int w, uint32_t gen) {
  const int n = steal_n_.load(std::memory_order_relaxed);
  const int parts = steal_parts_.load(std::memory_order_relaxed);
  if (n <= 0 || n > steal_capacity_ || parts < 1) return;
  auto claim = [&](int t) {
    uint32_t open = gen;
    if (claims_[size_t(t)].compare_exchange_strong(open, 0, std::memory_order_acq_rel,
                                                   std::memory_order_relaxed))
      run_task(t);
  };
  auto begin = [&](int p) { return int(int64_t(n) * p / parts); };
  if (w < parts)
    for (int t = begin(w); t < begin(w + 1); ++t) claim(t);
  for (int q = 1; q <= parts; ++q) {
    const int p = (w + q) % parts;
    if (p == w && w < parts) continue;
    for (int t = begin(p + 1) - 1; t >= begin(p); --t) claim(t);
  }
}

void WorkerPool::run_stealing(int n, int parts, Trampoline fn, void* ctx) {
  if (n <= 0) return;
  refuse_during_background();
  if (threads_ == 1) {
    for (int t = 0; t < n; ++t) fn(ctx, t);
    return;
  }
  if (n > steal_capacity_)
    throw std::invalid_argument("WorkerPool: a stealable job of " + std::to_string(n) +
                                " tasks, capacity " + std::to_string(steal_capacity_));
  fn_ = fn;
  ctx_ = ctx;
  error_ = nullptr;
  const uint32_t gen = next_generation(true);
  tasks_done_.store(0, std::memory_order_relaxed);
  steal_n_.store(n, std::memory_order_relaxed);
  steal_parts_.store(parts < 1 ? 1 : parts, std::memory_order_relaxed);
  for (int t = 0; t < n; ++t) claims_[size_t(t)].store(gen, std::memory_order_relaxed);
  generation_.store(gen, std::memory_order_release);  // publishes the job and its claims
  generation_.notify_all();
  steal_tasks(0, gen);
  // What is left are tasks a worker is running: spin for them, offering the
  // core now and then (a worker descheduled on a loaded machine may take it),
  // then sleep until the last one is done.
  int done = tasks_done_.load(std::memory_order_acquire);
  for (int i = 0; i < kSpins && done != n; ++i) {
    cpu_pause();
    if (i % kPausesPerYield == kPausesPerYield - 1) std::this_thread::yield();
    done = tasks_done_.load(std::memory_order_acquire);
  }
  while (done != n) {
    tasks_done_.wait(done, std::memory_order_acquire);
    done = tasks_done_.load(std::memory_order_acquire);
  }
  rethrow_worker_error();
}

}  // namespace skyisle::sim
