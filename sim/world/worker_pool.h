// sim/world/worker_pool.h — the one persistent thread pool of the project: VecEnv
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
//
// A caller that hands off once per step from outside (Python's VecEnv, whose
// policy runs between steps) asks for two things more (WorkerPoolOptions):
// a longer bounded spin, so workers are still awake when the next step comes
// after the caller's own work, and stealable jobs (for_each_task_stealing):
// worker w owns a range of tasks, but any task nobody has started yet is run
// by whoever is free, the caller included, so a worker that sleeps or is
// descheduled on a loaded machine never holds a step up for its time slice.
#pragma once
#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace skyisle::sim {

struct WorkerPoolOptions {
  // Microseconds an idle worker keeps spinning (pausing, yielding the core to
  // runnable threads) after its last job before it sleeps; 0: a short spin of
  // a few microseconds only. Bounded either way: an idle pool blocks.
  int spin_us = 0;
  // Most tasks a stealable job may have (claims are allocated once, here).
  int steal_capacity = 0;
};

class WorkerPool {
 public:
  explicit WorkerPool(int threads = 1, const WorkerPoolOptions& options = {});
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return threads_; }
  // Most tasks for_each_task_stealing takes (WorkerPoolOptions::steal_capacity).
  int steal_capacity() const { return steal_capacity_; }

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
  // Runs f(task) once for each task in [0, n) (n <= steal_capacity); the tasks
  // are split into `parts` contiguous ranges as n * p / parts, range p owned by
  // worker p, which runs its own in order first; then every thread, the caller
  // included, runs tasks of other ranges not started yet. Which thread runs a
  // task depends on timing, so tasks must not depend on the thread (VecEnv's
  // envs share nothing). Returns when all n are done.
  template <typename F>
  void for_each_task_stealing(int n, int parts, F&& f) {
    using Fn = std::remove_reference_t<F>;
    run_stealing(n, parts, [](void* ctx, int t) { (*static_cast<Fn*>(ctx))(t); },
                 const_cast<void*>(static_cast<const void*>(&f)));
  }
  // Starts f(w) on every worker w in [1, size()) and returns at once: the
  // caller's thread is free while they run (VecEnv's asynchronous stepping,
  // whose workers serve a queue until told to stop). f must outlive the job;
  // join_background() waits for every f(w) to return and rethrows the first
  // exception. No other job may be run until then (run() refuses it).
  template <typename F>
  void start_background(F& f) {
    start_background_impl([](void* ctx, int w) { (*static_cast<F*>(ctx))(w); }, static_cast<void*>(&f));
  }
  void join_background();
  bool background_running() const { return background_; }
  // WorkerPoolOptions::spin_us, for loops that wait in the pool's manner.
  int spin_us() const { return spin_us_; }

 private:
  using Trampoline = void (*)(void*, int);
  void run(int n, bool per_worker, Trampoline fn, void* ctx);
  void run_stealing(int n, int parts, Trampoline fn, void* ctx);
  void start_background_impl(Trampoline fn, void* ctx);
  void refuse_during_background() const;
  void wait_pending();
  void worker_loop(int w);
  void run_share(int w);
  void steal_tasks(int w, uint32_t gen);
  void run_task(int t);
  uint32_t wait_for_job(uint32_t seen) const;
  uint32_t next_generation(bool stealable);
  void rethrow_worker_error();

  int threads_ = 1;
  int spin_us_ = 0;
  int steal_capacity_ = 0;
  std::vector<std::thread> workers_;
  // Written by the caller, read by the workers; each hot atomic on its own line.
  // generation_: 2 * job number, + 1 for a stealable job (workers read which
  // kind from it without touching the job's fields).
  alignas(64) std::atomic<uint32_t> generation_{0};
  alignas(64) std::atomic<int> pending_{0};
  alignas(64) std::atomic<int> tasks_done_{0};  // stealable job: tasks finished
  alignas(64) std::atomic<bool> stop_{false};
  // Stealable job: claims_[t] holds the job's generation while task t is open
  // and 0 once a thread took it; size and split as relaxed atomics, since a
  // worker that woke late may read them while the next job is published (it
  // then fails every claim and touches nothing else).
  std::unique_ptr<std::atomic<uint32_t>[]> claims_;
  std::atomic<int> steal_n_{0}, steal_parts_{1};
  uint32_t jobs_ = 0;  // caller only
  // Current job (published before generation_ is bumped).
  Trampoline fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0;
  bool per_worker_ = false;
  bool background_ = false;  // caller only: a start_background job not joined yet
  std::mutex error_mu_;
  std::exception_ptr error_;
};

}  // namespace skyisle::sim
