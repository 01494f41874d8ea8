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
// Columns: each per-slot array is one row of columns() (the sim/scenario/scenario_fields.h
//   habit): its checkpoint name and dtype, its member and its elements per slot.
//   Allocation, clear(), memory_bytes(), slot_bytes() and the checkpoint tensors
//   (rl/replay_state_io.cpp) all walk that table, so a new column is one member,
//   one row, and the lines of add()/gather() that use it.
// Not thread-safe; one writer/sampler at a time.
#pragma once
#include <cstddef>
#include <cstdint>
#include <variant>
#include <vector>

#include "sim/world/random.h"
#include "rl/aligned_allocator.h"
#include "rl/safetensors.h"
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

// Elements of one slot's row that a ReplayConfig implies (the column widths).
struct ReplayRowSizes {
  size_t obs = 0;      // joint observation floats, critic_obs included (total_obs)
  size_t act = 0;      // joint action floats (total_act)
  size_t cont = 0;     // continuous action floats of all agents
  size_t heads = 0;    // discrete heads of all agents
  size_t agents = 0;
  bool soft_actions = false;  // ReplayConfig::store_soft_actions
};
ReplayRowSizes replay_row_sizes(const std::vector<AgentSpec>& agents, size_t critic_obs, bool soft_actions);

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
  size_t total_obs() const { return sizes_.obs; }
  size_t total_act() const { return sizes_.act; }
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
  // Bytes one slot costs, for the trainer's memory plan and automatic buffer size
  // (rl/memory_plan.cpp; docs/training.md): every column at store_soft_actions = false,
  // plus, when prioritized, 16 bytes of the sum tree (one double of the sum tree
  // and one of the min tree per leaf; the inner nodes are not counted, which keeps
  // the documented automatic sizes, 500,000 slots up to 10 v 10 and 27,868 at 50 v 50).
  // critic_obs: floats of the critic-only block (a whole number).
  static double slot_bytes(const std::vector<AgentSpec>& agents, bool prioritized, double critic_obs = 0);
  void clear();

 private:
  friend struct ReplayStateIO;  // checkpoint save/restore (rl/replay_state_io.cpp, trainer)
  static constexpr uint32_t kNone = 0xffffffffu;
  enum Flags : uint8_t { kTransition = 1, kTerminated = 2, kTruncated = 4 };
  uint32_t alloc_slot();
  void mark_ready(uint32_t slot);

  // Storage, indexed by slot; columns() lists every array.
  using HugeHalves = std::vector<uint16_t, Aligned64Allocator<uint16_t>>;
  using ColumnMember = std::variant<HugeHalves PrioritizedReplay::*, std::vector<uint8_t> PrioritizedReplay::*,
                                    std::vector<uint16_t> PrioritizedReplay::*, std::vector<uint32_t> PrioritizedReplay::*,
                                    std::vector<uint64_t> PrioritizedReplay::*, std::vector<float> PrioritizedReplay::*>;
  struct Column {
    const char* name;                         // checkpoint tensor "{prefix}.{name}"
    DType dtype;                              // as stored in checkpoints
    ColumnMember member;
    size_t (*width)(const ReplayRowSizes&);   // elements per slot
    bool scalar;                              // one element per slot: tensor [n], else [n][width]
    uint64_t fill;                            // every element's value at construction
    bool reset;                               // clear() refills it (links and bookkeeping; the
                                              // payload of a slot is written before it is read)
    const char* doc;
    size_t element_bytes() const;
  };
  static const std::vector<Column>& columns();
  // f(the column's vector) for column c of r (const or not).
  template <class R, class F>
  static void visit_column(R& r, const Column& c, F&& f) {
    std::visit([&](auto m) { f(r.*m); }, c.member);
  }

  ReplayConfig cfg_;
  ReplayRowSizes sizes_;
  std::vector<size_t> obs_off_, act_off_;
  // The two stores that grow with the team (gigabytes at 50 v 50): huge pages (rl/aligned_allocator.h).
  HugeHalves obs_, act_half_;
  std::vector<uint8_t> act_idx_, flags_;
  std::vector<float> rew_;
  std::vector<uint32_t> next_;
  std::vector<uint16_t> stream_;
  std::vector<uint64_t> seq_;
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
