// rl/worker_pool.h — the trainer's thread pool is the project's one pool,
// sim::WorkerPool (sim/world/worker_pool.h): rl depends on sim, so it lives there and
// VecEnv runs on the same type.
#pragma once
#include "sim/world/worker_pool.h"

namespace skyisle::rl {

using WorkerPool = sim::WorkerPool;

}  // namespace skyisle::rl
