// sim/vec_env.h — many independent arenas stepped in one call over contiguous
// buffers owned by the caller (PufferLib style). Arena k is seeded from
// mix_seed(seed, k) and re-seeded per episode, so results depend only on
// (scenario, seed, num_envs), never on the thread count.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "sim/arena.h"

namespace skyisle::sim {

struct VecEnvBuffers {
  // Per env, per uav slot: obs at obs + env*obs_stride + obs_offset(slot).
  float* obs = nullptr;          // [E][obs_stride]
  float* rewards = nullptr;      // [E][num_uavs]
  uint8_t* terminated = nullptr; // [E]
  uint8_t* truncated = nullptr;  // [E]
};

class VecEnv {
 public:
  VecEnv(const Scenario& s, int num_envs, uint64_t seed, int threads = 1);
  ~VecEnv();

  int num_envs() const;
  int num_uavs() const;
  int obs_stride() const;                 // floats per env (all uavs concatenated)
  int obs_offset(int slot) const;         // start of slot's obs inside one env's block
  int obs_size(int slot) const;

  // Caller-owned buffers, borrowed for the lifetime of the VecEnv.
  void bind(const VecEnvBuffers& b);
  // Resets every env and writes initial observations.
  void reset();
  // actions: [E][num_uavs]. Steps every env; an env that ends writes its final
  // rewards/flags, then auto-resets and writes the new episode's observation.
  void step(std::span<const UavAction> actions);

  Arena& arena(int k);
  const Arena& arena(int k) const;
  // Metrics of the last finished episode of env k (valid after a done flag).
  const EpisodeMetrics& last_metrics(int k, int team) const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace skyisle::sim
