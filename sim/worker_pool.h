// sim/worker_pool.h — the one persistent thread pool of the project: VecEnv
// steps its environments on it and the trainer runs its parallel loops on it
// (rl/worker_pool.h is an alias). Threads are created once and the caller's
// thread is worker 0.
//
// Determinism: parallel_for runs task t on worker t % size(); for_each_worker
// runs f(w) exactly once on worker w. Tasks must write disjoint memory and
// callers reduce results afterwards in a fixed order, so results never depend
// on scheduling. No allocation per call: the callable is passed by address
// through a trampoline, not a std::function.
//
// Hand-off: a job is published by bumping an atomic generation; idle workers
// spin briefly (a hand-off is a few microseconds when the cores are free) and
// then sleep in std::atomic::wait (a futex), so an oversubscribed machine does
// not burn its cores spinning. Callers that can batch work (VecEnv::run_steps)
// should hand off once per batch, not once per tiny task.
#pragma once
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace skyisle::sim {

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
    run(n, false, [](void* ctx, int t) { (*static_cast<Fn*>(ctx))(t); },
        const_cast<void*>(static_cast<const void*>(&f)));
  }
  // Runs f(w) once on each worker w in [0, size()) — for static splits where
  // worker w owns a fixed range of data (VecEnv's envs).
  template <typename F>
  void for_each_worker(F&& f) {
    using Fn = std::remove_reference_t<F>;
    run(threads_, true, [](void* ctx, int w) { (*static_cast<Fn*>(ctx))(w); },
        const_cast<void*>(static_cast<const void*>(&f)));
  }

 private:
  using Trampoline = void (*)(void*, int);
  void run(int n, bool per_worker, Trampoline fn, void* ctx);
  void worker_loop(int w);
  void run_share(int w);

  int threads_ = 1;
  std::vector<std::thread> workers_;
  // Written by the caller, read by the workers; each hot atomic on its own line.
  alignas(64) std::atomic<uint32_t> generation_{0};
  alignas(64) std::atomic<int> pending_{0};
  alignas(64) std::atomic<bool> stop_{false};
  // Current job (published before generation_ is bumped).
  Trampoline fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0;
  bool per_worker_ = false;
  std::mutex error_mu_;
  std::exception_ptr error_;
};

}  // namespace skyisle::sim
