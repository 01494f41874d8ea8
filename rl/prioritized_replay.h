// rl/prioritized_replay.h — ONE joint replay buffer of timesteps for all learning
// agents (paper 2.1.2 and 2.2 (1): a global priority per timestep from the
// centralized critics' TD errors, applied to every agent's sample), proportional
// prioritization over a sum tree, n-step returns computed at sample time
// (rl/nstep.h), and a uniform mode for the plain `maddpg` variant.
//
// Storage (allocated and zero-filled at construction, so RSS is predictable):
//   slot s holds the JOINT observation of one timestep of one env stream,
//   agents concatenated in AgentSpec order, as float16 (rl/float16.h: abs error
//   <= 2.44e-4 for |x| <= 1); the joint action; per-agent rewards (float32);
//   flags; the stream id; and next[s], the slot holding the following
//   observation of the same stream. Each observation is stored ONCE: the next
//   observation of slot s is the observation of slot next[s].
// Episode ends: add() with terminated/truncated also stores the episode's final
//   observation in an extra OBS-ONLY slot (no action/reward; never sampled), and
//   links the last transition to it. A truncated episode therefore bootstraps from
//   its real final state. Each episode costs one extra slot.
// Sampleable slots: a transition slot s is sampleable once its n-step window is
//   known, i.e. the stream has stored n more slots after it or the episode ended
//   inside the window. Non-sampleable slots have priority 0 in the tree. When the
//   ring wraps, the oldest slot is overwritten; every slot a sampleable window
//   references is newer than the window's start, so windows never dangle.
// Actions: per agent, `continuous` floats followed by one one-hot/soft block per
//   discrete head (the actor output layout). With store_soft_actions = false
//   (default) a discrete head is stored as its argmax index (uint8) and sampled
//   back as an exact one-hot: the action the environment executed
//   (straight-through). With true, all action floats are stored as float16.
//   Continuous action floats are float16 in both modes.
// Priorities: p_i = (|delta_i| + eps)^alpha in the tree (Schaul et al. 2016,
//   paper eq. (3)-(4)); new samples get the running max priority; IS weights
//   w = (N P(i))^-beta / max w with beta passed by the caller (annealed 0.4 -> 1).
// Uniform mode (prioritized = false): every sampleable slot has tree value 1, so
//   stratified sampling is uniform; IS weights are all 1; update_priorities is a no-op.
// Not thread-safe; one writer/sampler at a time.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/random.h"
#include "rl/aligned_allocator.h"
#include "rl/sum_tree.h"

namespace skyisle::rl {

// How the agents' TD errors of one joint transition become its one priority.
enum class PriorityMode : uint8_t { Mean, Max };

struct AgentSpec {
  int obs_dim = 0;
  int continuous = 2;                 // continuous action floats (tanh heads)
  std::vector<int> discrete_heads;    // choices per discrete head (each <= 256)
  int action_dim() const;             // continuous + sum(discrete_heads)
};

struct ReplayConfig {
  size_t capacity = 500000;           // slots (paper Table 2: 5e5)
  // Floats stored after the agents' observations in every row (a critic-only
  // block, rl/maddpg.h critic_obs); part of total_obs().
  int critic_obs = 0;
  std::vector<AgentSpec> agents;      // learning agents, in joint order
  int num_streams = 1;                // env streams (vectorised rollouts)
  int n_step = 3;                     // 1 = plain one-step TD
  float gamma = 0.95f;                // paper Table 2
  bool prioritized = true;
  double alpha = 0.6;                 // paper Table 2 / Schaul et al.
  double priority_eps = 1e-6;
  bool store_soft_actions = false;
};

// Caller-owned output buffers for one batch of B rows (row-major). Any pointer
// may be nullptr to skip that output.
struct ReplayBatch {
  float* obs = nullptr;          // [B][total_obs]   joint observation s_i
  float* actions = nullptr;      // [B][total_act]   joint action a_i
  float* next_obs = nullptr;     // [B][total_obs]   s_{i+m} (bootstrap state; the
                                 //                  stored final obs or zeros if none)
  float* returns = nullptr;      // [B][num_agents]  local n-step returns R_a
  float* team_return = nullptr;  // [B]              team n-step return
  float* discount = nullptr;     // [B]              gamma^m, 0 if terminal in window
  float* weights = nullptr;      // [B]              IS weights (1 in uniform mode)
  uint32_t* indices = nullptr;   // [B]              slots, for update_priorities
  int32_t* steps = nullptr;      // [B]              m
};

// Owns buffers sized for one batch (allocate once at init; reuse every update).
struct ReplayBatchStorage {
  int batch = 0;
  std::vector<float> obs, actions, next_obs, returns, team_return, discount, weights;
  std::vector<uint32_t> indices;
  std::vector<int32_t> steps;
  ReplayBatchStorage() = default;
  ReplayBatchStorage(int B, size_t total_obs, size_t total_act, int num_agents);
  ReplayBatch view();
};

class PrioritizedReplay {
 public:
  explicit PrioritizedReplay(const ReplayConfig& cfg);

  const ReplayConfig& config() const { return cfg_; }
  int num_agents() const { return int(cfg_.agents.size()); }
  size_t total_obs() const { return total_obs_; }
  size_t total_act() const { return total_act_; }
  // Offsets of agent a's block inside a joint obs / action row.
  size_t obs_offset(int a) const { return obs_off_[a]; }
  size_t act_offset(int a) const { return act_off_[a]; }

  // Appends one timestep of `stream`: obs s_t [total_obs], action a_t
  // [total_act] (actor-output layout), rewards r_t [num_agents], and the episode
  // flags after the step. When terminated or truncated, final_obs [total_obs] is
  // the episode's last observation s_{t+1} (required when truncated, throws
  // std::invalid_argument if null; may be null when terminated). The stream's next
  // add() starts a new episode. Never allocates.
  void add(int stream, const float* obs, const float* action, const float* rewards,
           bool terminated, bool truncated, const float* final_obs = nullptr);

  // Samples B rows with stratified proportional sampling (uniform mode: uniform).
  // beta: IS exponent for this update. Throws std::logic_error when nothing is
  // sampleable yet. Draws exactly B rng.uniform_double() values. Never allocates.
  void sample(int B, double beta, sim::Rng& rng, const ReplayBatch& out) const;

  // Writes the sample of slot s (sampleable) into row `row` of out (weights and
  // indices untouched). For tests and inspection.
  void gather(uint32_t slot, int row, const ReplayBatch& out) const;

  // td_abs[j] = |TD error| of row j's timestep (the trainer's global priority:
  // mean or max over agents' critics). Slots overwritten since sampling, or no
  // longer sampleable, are skipped.
  void update_priorities(const uint32_t* indices, const float* td_abs, int B);

  size_t size() const { return size_; }            // occupied slots
  size_t sampleable() const { return tree_.count_nonzero(); }
  bool is_sampleable(uint32_t slot) const { return tree_.get(slot) > 0.0; }
  uint64_t steps_added() const { return steps_added_; }  // transitions ever added
  double max_priority() const { return max_priority_; }  // raw, before alpha
  double priority(uint32_t slot) const { return tree_.get(slot); }  // p^alpha in tree
  // Bytes allocated for the storage arrays (for the memory report).
  size_t memory_bytes() const;
  void clear();

 private:
  friend struct ReplayStateIO;  // checkpoint save/restore (rl/replay_state_io.cpp, trainer)
  static constexpr uint32_t kNone = 0xffffffffu;
  enum Flags : uint8_t { kTransition = 1, kTerminated = 2, kTruncated = 4 };
  uint32_t alloc_slot();
  void mark_ready(uint32_t slot);

  ReplayConfig cfg_;
  size_t total_obs_ = 0, total_act_ = 0, total_cont_ = 0, total_heads_ = 0;
  std::vector<size_t> obs_off_, act_off_;
  // Storage, indexed by slot.
  // The two stores that grow with the team (gigabytes at 50 v 50): huge pages (rl/aligned_allocator.h).
  std::vector<uint16_t, Aligned64Allocator<uint16_t>> obs_;       // [capacity][total_obs] float16
  std::vector<uint16_t, Aligned64Allocator<uint16_t>> act_half_;  // [capacity][total_cont or total_act] float16
  std::vector<uint8_t> act_idx_;     // [capacity][total_heads] argmax indices
  std::vector<float> rew_;           // [capacity][num_agents]
  std::vector<uint32_t> next_;       // [capacity]
  std::vector<uint8_t> flags_;       // [capacity]
  std::vector<uint16_t> stream_;     // [capacity]
  std::vector<uint64_t> seq_;        // [capacity] global write counter (overwrite check)
  SumTree tree_;
  // Per stream: last slot of the current episode and the pending (not yet
  // sampleable) transitions, as (slot, seq) in a ring of n entries.
  struct Stream {
    uint32_t last = kNone;
    uint64_t last_seq = 0;
    std::vector<uint32_t> pending;
    std::vector<uint64_t> pending_seq;
    int head = 0, count = 0;
  };
  std::vector<Stream> streams_;
  uint32_t write_ = 0;
  size_t size_ = 0;
  uint64_t seq_counter_ = 0, steps_added_ = 0;
  double max_priority_ = 1.0;
};

}  // namespace skyisle::rl
