// sim/worker_pool.cpp — see worker_pool.h.
#include "sim/worker_pool.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SKYISLE_PAUSE() _mm_pause()
#else
#define SKYISLE_PAUSE() ((void)0)
#endif

namespace skyisle::sim {

namespace {
// Spin iterations before sleeping: ~10-20 us of pause instructions, enough to
// catch the next batch of a busy loop without burning a shared core for long.
constexpr int kSpins = 2000;
}  // namespace

WorkerPool::WorkerPool(int threads) : threads_(threads < 1 ? 1 : threads) {
  workers_.reserve(size_t(threads_ - 1));
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  for (auto& t : workers_) t.join();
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

void WorkerPool::worker_loop(int w) {
  uint32_t seen = 0;
  for (;;) {
    uint32_t g = generation_.load(std::memory_order_acquire);
    for (int i = 0; i < kSpins && g == seen; ++i) {
      SKYISLE_PAUSE();
      g = generation_.load(std::memory_order_acquire);
    }
    while (g == seen) {
      generation_.wait(seen, std::memory_order_acquire);
      g = generation_.load(std::memory_order_acquire);
    }
    seen = g;
    if (stop_.load(std::memory_order_acquire)) return;
    run_share(w);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

void WorkerPool::run(int n, bool per_worker, Trampoline fn, void* ctx) {
  if (n <= 0) return;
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
  generation_.fetch_add(1, std::memory_order_acq_rel);  // publishes the job
  generation_.notify_all();
  run_share(0);
  int left = pending_.load(std::memory_order_acquire);
  for (int i = 0; i < kSpins && left != 0; ++i) {
    SKYISLE_PAUSE();
    left = pending_.load(std::memory_order_acquire);
  }
  while (left != 0) {
    pending_.wait(left, std::memory_order_acquire);
    left = pending_.load(std::memory_order_acquire);
  }
  if (error_) {
    auto e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

}  // namespace skyisle::sim
