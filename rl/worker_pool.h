// rl/worker_pool.h — the trainer's thread pool is the project's one pool,
// sim::WorkerPool (sim/world/worker_pool.h): rl depends on sim, so it lives there and
// VecEnv runs on the same type.
#pragma once
#include <atomic>

#include "sim/world/worker_pool.h"

namespace skyisle::rl {

using WorkerPool = sim::WorkerPool;

// Runs f(t) for t in [0, n): on the caller's thread without a pool, as a
// stealable job when the pool has claims for n tasks (whichever thread is free
// takes a task nobody started, so a worker descheduled on a loaded machine never
// holds the job up, and tasks of unequal cost balance), else parallel_for. The
// tasks must write disjoint memory and not depend on the thread that runs them:
// the results are then the same for any thread count and schedule.
template <typename F>
void run_tasks(WorkerPool* pool, int n, F&& f) {
  if (!pool || pool->size() == 1 || n <= 1) {
    for (int t = 0; t < n; ++t) f(t);
  } else if (n <= pool->steal_capacity()) {
    pool->for_each_task_stealing(n, pool->size(), f);
  } else {
    pool->parallel_for(n, f);
  }
}

// Runs f(t, w) for t in [0, n), w the worker running it (0 .. pool->size() - 1,
// 0 without a pool), so that a task may use its worker's scratch: every worker
// takes the next task nobody took yet until none is left, so tasks of unequal
// cost balance and a worker descheduled on a loaded machine finds the job done.
// As for run_tasks, the tasks must write disjoint memory (apart from the
// worker's scratch) for the results to be the same for any thread count.
template <typename F>
void run_tasks_on_workers(WorkerPool* pool, int n, F&& f) {
  if (!pool || pool->size() == 1 || n <= 1) {
    for (int t = 0; t < n; ++t) f(t, 0);
    return;
  }
  std::atomic<int> next{0};
  pool->for_each_worker([&](int w) {
    for (int t = next.fetch_add(1, std::memory_order_relaxed); t < n; t = next.fetch_add(1, std::memory_order_relaxed))
      f(t, w);
  });
}

}  // namespace skyisle::rl
