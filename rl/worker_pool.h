// rl/worker_pool.h — a persistent pool of threads for the trainer's parallel
// loops (agents' updates, per-agent actor inference). Threads are created once
// (no thread start per update) and the caller's thread is worker 0.
//
// Determinism: task t always runs on worker t % size(), and tasks must be
// independent (write disjoint memory); callers reduce results afterwards in task
// order, so results never depend on scheduling. No allocation per call: the
// callable is passed by address through a trampoline, not a std::function.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace skyisle::rl {

class WorkerPool {
 public:
  explicit WorkerPool(int threads = 1);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return threads_; }

  // Runs f(task) for task in [0, n); returns when all are done. The first
  // exception thrown by a task is rethrown here (after every worker finished).
  template <typename F>
  void parallel_for(int n, F&& f) {
    using Fn = std::remove_reference_t<F>;
    run(n, [](void* ctx, int t) { (*static_cast<Fn*>(ctx))(t); }, const_cast<void*>(static_cast<const void*>(&f)));
  }

 private:
  using Trampoline = void (*)(void*, int);
  void run(int n, Trampoline fn, void* ctx);
  void worker_loop(int w);
  void run_share(int w);

  int threads_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  // Current job.
  Trampoline fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0;
  std::exception_ptr error_;
};

}  // namespace skyisle::rl
