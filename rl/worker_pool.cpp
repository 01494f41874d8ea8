// rl/worker_pool.cpp — see worker_pool.h.
#include "rl/worker_pool.h"

#include <stdexcept>

namespace skyisle::rl {

WorkerPool::WorkerPool(int threads) : threads_(threads < 1 ? 1 : threads) {
  workers_.reserve(size_t(threads_ - 1));
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : workers_) t.join();
}

void WorkerPool::run_share(int w) {
  for (int t = w; t < n_; t += threads_) {
    try {
      fn_(ctx_, t);
    } catch (...) {
      std::lock_guard<std::mutex> lk(mu_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void WorkerPool::worker_loop(int w) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(mu_);
      start_cv_.wait(lk, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    run_share(w);
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

void WorkerPool::run(int n, Trampoline fn, void* ctx) {
  if (n <= 0) return;
  fn_ = fn;
  ctx_ = ctx;
  n_ = n;
  error_ = nullptr;
  if (threads_ == 1 || n == 1) {
    // Same assignment rule as the threaded path would give task 0 .. n-1 in order.
    for (int t = 0; t < n; ++t) fn_(ctx_, t);
    return;
  }
  {
    std::lock_guard<std::mutex> lk(mu_);
    pending_ = threads_ - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  run_share(0);
  std::unique_lock<std::mutex> lk(mu_);
  done_cv_.wait(lk, [&] { return pending_ == 0; });
  if (error_) {
    auto e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

}  // namespace skyisle::rl
