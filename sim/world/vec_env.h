// sim/world/vec_env.h — many independent arenas stepped in one call over contiguous
// buffers owned by the caller (PufferLib style). Arena k is seeded from
// mix_seed(seed, k) and re-seeded per episode (or, with Episodes::ByCaller,
// from the seed the caller gives each episode), so results depend only on
// (scenario, seeds, num_envs), never on the thread count or the batching.
// The trainer's rollouts and `skyisle bench sim` both run on it.
//
// Threads: the envs are split statically into contiguous ranges, one per
// worker of a sim::WorkerPool (owned, or shared with the trainer); worker w
// creates, resets and steps only its own envs, so each Box2D world lives in
// memory its thread allocated and no two threads write the same env's data.
// step() hands off once per step (a policy outside picks every step's
// actions); run_steps() hands off once per batch of many steps with the
// actions chosen per env on the env's own thread — use it whenever the
// actions can be computed per env (scripted policies, per-env inference,
// benchmarks): a per-step hand-off costs more than a 10 v 10 step on a busy
// machine (see `skyisle bench sim --sweep`).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "sim/world/arena.h"
#include "sim/world/worker_pool.h"

namespace skyisle::sim {

// How episodes start. AutoReset: every env runs episodes back to back, episode
// e of env k seeded mix_seed(mix_seed(seed, k), e). ByCaller: an env is idle
// until start(k, seed) and idle again when that episode ends; step() and
// run_steps() skip idle envs — for a caller that runs a fixed number of
// episodes with seeds of its own (the trainer's rounds).
enum class Episodes { AutoReset, ByCaller };

struct VecEnvOptions {
  Episodes episodes = Episodes::AutoReset;
  // Workers of the pool that step envs (0: all). 1 steps every env on the
  // caller's thread with no hand-off — what a few envs want when a pool
  // hand-off costs more than a step (the trainer below 8 envs).
  int workers = 0;
  // step() hands the envs to the pool as a stealable job (WorkerPool::
  // for_each_task_stealing; the pool needs steal_capacity >= num_envs): each
  // env still belongs to its worker's range, but an env its worker has not
  // started is stepped by whichever thread is free, so a worker asleep or
  // descheduled between two steps never stalls one. For callers that step
  // once per call from outside (Python); the bytes are the same either way.
  bool steal = false;
};

struct VecEnvBuffers {
  // Per env, per uav slot: obs at obs + env*obs_stride + obs_offset(slot).
  float* obs = nullptr;          // [E][obs_stride]
  float* rewards = nullptr;      // [E][num_uavs]
  uint8_t* terminated = nullptr; // [E]
  uint8_t* truncated = nullptr;  // [E]
  // [E][obs_stride]: when an episode ends under AutoReset, its last
  // observation (before the reset overwrites obs); rows of other envs untouched.
  float* final_obs = nullptr;
};

class VecEnv {
 public:
  // Owns a pool of `threads` workers (clamped to [1, num_envs]).
  VecEnv(const Scenario& s, int num_envs, uint64_t seed, int threads = 1);
  // Runs on a pool shared with other users (it must outlive the VecEnv and
  // must not be running another job while this VecEnv steps).
  VecEnv(const Scenario& s, int num_envs, uint64_t seed, WorkerPool& pool, const VecEnvOptions& options = {});
  ~VecEnv();
  VecEnv(const VecEnv&) = delete;
  VecEnv& operator=(const VecEnv&) = delete;

  int num_envs() const;
  int num_uavs() const;
  int obs_stride() const;                 // floats per env (all uavs concatenated)
  int obs_offset(int slot) const;         // start of slot's obs inside one env's block
  int obs_size(int slot) const;
  int threads() const;                    // workers stepping envs
  // Envs of worker w: [env_begin(w), env_end(w)).
  int env_begin(int w) const;
  int env_end(int w) const;
  WorkerPool& pool();

  // Caller-owned buffers, borrowed for the lifetime of the VecEnv. Any pointer
  // may be null (that output is then not written).
  void bind(const VecEnvBuffers& b);
  // AutoReset: resets every env (episode 0) and writes initial observations.
  // ByCaller: makes every env idle.
  void reset();
  // reset(), after giving env k the base seed env_seeds[k] (one per env): its
  // episode e is then seeded mix_seed(env_seeds[k], e) instead of
  // mix_seed(mix_seed(seed, k), e) — Gymnasium's reset(seed=[...]), one seed per env.
  void reset(std::span<const uint64_t> env_seeds);
  // Env k's base seed (mix_seed(seed, k) unless reset(env_seeds) gave another).
  uint64_t env_seed(int k) const;
  // ByCaller: starts a new episode in env k seeded `seed` (writes its first
  // observation); an episode still running there is abandoned.
  void start(int k, uint64_t seed);
  // Whether env k is in an episode (always true under AutoReset).
  bool running(int k) const;
  // actions: [E][num_uavs]. Steps every running env; an env that ends writes
  // its final rewards/flags, then (AutoReset) resets and writes the new
  // episode's observation, or (ByCaller) stays as it ended, idle, its arena
  // holding the final state. Idle envs' actions are ignored.
  void step(std::span<const UavAction> actions);
  // The same for env k alone (actions: its num_uavs commands), on the caller's
  // thread: for a caller that runs its own per-env work around the step in one
  // parallel loop (rl/rollout.cpp). Distinct envs may step concurrently.
  void step_env(int k, std::span<const UavAction> actions);

  // Steps every env `steps` times with one hand-off to the workers. Before
  // each step of env k, act(k, i, out) fills out (num_uavs actions, zeroed);
  // at that moment the bound buffers hold env k's current observation and the
  // rewards/flags of its previous step. after(k, i), when given, runs after
  // step i of env k (rewards/flags of that step in the buffers; the obs is the
  // next one, after an auto-reset the new episode's first). Both run on env
  // k's worker thread, env by env (each env's steps in order), so they must
  // touch only env k's data. The bytes equal `steps` calls of step() with the
  // same actions.
  template <typename Act>
  void run_steps(int steps, Act&& act) {
    auto none = [](int, int) {};
    run_steps(steps, act, none);
  }
  template <typename Act, typename After>
  void run_steps(int steps, Act&& act, After&& after) {
    using A = std::remove_reference_t<Act>;
    using B = std::remove_reference_t<After>;
    run_steps_impl(steps,
                   [](void* c, int k, int i, std::span<UavAction> out) { (*static_cast<A*>(c))(k, i, out); },
                   const_cast<void*>(static_cast<const void*>(&act)),
                   [](void* c, int k, int i) { (*static_cast<B*>(c))(k, i); },
                   const_cast<void*>(static_cast<const void*>(&after)));
  }

  // --- Asynchronous stepping (EnvPool's send / recv) --------------------------
  // For a policy outside (Python) that should not make every env wait for the
  // slowest one and for itself: it acts on the envs that are ready while the
  // others step. send(): each env of env_ids (idle: after reset(), or returned
  // by recv() since its last send) gets its num_uavs actions (copied, from
  // actions[i * num_uavs ...] for env_ids[i]) and is queued; a worker of the
  // pool, or the caller inside recv(), steps it exactly as step() would (same
  // bytes, auto-reset included). recv(): waits until at least min_envs sent
  // envs have finished their step (fewer if fewer are in flight), writes the
  // ids of up to out.size() finished ones in the order they finished and
  // returns how many; their rows of the bound buffers are the caller's to read
  // until they are sent again. Each env's trajectory depends only on its own
  // actions; which envs a recv() returns depends on timing. Workers serve the
  // queue from the first send() until a synchronous call (step(), run_steps(),
  // reset(), start()) or the destructor, which first wait for the envs in
  // flight (step() and run_steps() refuse while any is: recv them first).
  // Idle workers spin for the pool's spin_us, then sleep.
  void send(std::span<const int> env_ids, std::span<const UavAction> actions);
  int recv(int min_envs, std::span<int> out);
  int in_flight() const;  // sent and not yet returned by recv()

  Arena& arena(int k);
  const Arena& arena(int k) const;
  // Metrics of the last finished episode of env k (valid after a done flag).
  const EpisodeMetrics& last_metrics(int k, int team) const;

 private:
  using ActFn = void (*)(void*, int, int, std::span<UavAction>);
  using AfterFn = void (*)(void*, int, int);
  void run_steps_impl(int steps, ActFn act, void* act_ctx, AfterFn after, void* after_ctx);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skyisle::sim
