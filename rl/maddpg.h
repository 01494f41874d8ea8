// rl/maddpg.h — MADDPG with per-agent actors and per-agent centralized critics
// (Lowe et al. 2017; paper section 2, Algorithm 1), the update the
// Rainbow pieces plug into (IS weights and n-step targets from the replay).
//
// Networks (paper 4.2: two hidden layers of 64, ReLU, Adam):
//   actor_i  : o_i [obs_i] -> 64 -> 64 -> raw [act_i]  (pre-tanh | logits, env_adapter.h)
//   critic_i : [o_1..o_N | x | a_1..a_N] [D] -> 64 -> 64 -> Q_i  (CTDE: all agents' obs+actions;
//              x = critic_obs floats of the row that only critics see, empty by default)
//   targets  : copies of both, soft-updated  theta' <- tau theta + (1 - tau) theta'.
// Update of one batch (B rows, row-major, joint rows in agent order):
//   a'_j   = mu'_j(o'_j) deterministic (tanh, one-hot argmax)           for every j
//   y_i    = R_i^(m) + disc * Q'_i(o', a')      disc = gamma^m, 0 at a terminal
//            (paper eq. n-step target: y = R^(n) + gamma^m Q'(s_{t+m}, mu'(o_{t+m})))
//   L_Q,i  = mean_b w_b (Q_i(o, a) - y_i)^2     w = PER IS weights (1 when uniform)
//   L_mu,i = -mean_b Q_i(o, a_1..mu_i(o_i)..a_N) + logit_reg * mean(raw_i^2)
//            with mu_i's discrete heads as straight-through Gumbel-softmax samples
//            (forward one-hot, backward through softmax((l+g)/T)); the other agents'
//            actions come from the batch (public MADDPG code).
//   priority_b = mean_i |delta_b,i| (or max_i), delta = y - Q  (paper 2.1.2: global TD error)
// Gradients are clipped to norm grad_clip (0.5, public MADDPG code) per network.
// Clipping mode (clip_mode): GlobalNorm (default) scales a network's whole gradient
// by min(1, clip / ||g||), keeping its direction (torch clip_grad_norm_); PerTensor
// is the public MADDPG code's tf.clip_by_norm on each variable (weights and biases
// of each layer separately), which changes the direction whenever some tensors
// are clipped and others are not. GlobalNorm stays the default: it is what the
// shipped policies and the results in docs/ were trained with, and the two modes
// agree whenever no tensor exceeds the norm.
// Residual actors (residual_logit > 0; Silver et al. 2018, "Residual Policy
// Learning"): the last act_i columns of o_i hold an expert's action vector e_i
// (its commands and one-hots, in the agent's frame), and every actor pass —
// rollouts, target actions, the actor loss — uses raw = mu_i(o_i) + prior(e_i),
// prior = atanh(e) on the continuous columns (|e| = 1 -> +-kSaturatedPrior, whose
// tanh is exactly +-1 in float) and residual_logit on e's chosen entry of each
// discrete head. The actor's last layer starts at zero, so the deterministic
// action starts as the expert's; learning moves the residual, the logit
// regulariser keeps the residual (not the prior) small.
// Only gradients that are used are computed: no dL/dInput for the critic's and
// the actor's inputs (data), and for the actor loss only dQ/d(a_i), the columns
// of agent i's actions in its critic's input.
// Agents update independently after the shared target pass, split over the worker
// pool (task i = agent i): deterministic for any thread count. No allocation in
// update(): every buffer is sized at construction for max_batch.
//
// Entity networks (arch = Entity; docs/training.md "Entity networks"): actors and
// critics are rl/entity_net.h networks, and every unit of one type shares ONE set
// of actor, critic and target tensors (parameter sharing across agents of a type,
// as in mean-field MARL and MAAC), so their size does not grow with the team and
// one trained set flies any team size. Each agent keeps its own network objects
// (workspaces) holding copies of its type's tensors. One update: the target pass
// for every agent; then, per type, the critic-loss gradients of update_agents
// agents of that type (all when 0; otherwise drawn without replacement by the
// type's first agent's rng), averaged into one Adam step of the shared critic,
// copied to every agent of the type; the same for the actors with the stepped
// critic; one Polyak step of the shared targets. The priority of a row is the mean
// (or max) |delta| over the agents that were updated.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "rl/adam.h"
#include "rl/entity_net.h"
#include "rl/mlp.h"
#include "rl/prioritized_replay.h"
#include "rl/worker_pool.h"
#include "sim/world/random.h"

namespace skyisle::rl {

// What entity networks need to know of a team: each unit's type, observation
// slots and heads, and the team's radar and jammer head sizes (the ally encoder's).
struct EntityUnit {
  bool recon = false;
  EntitySlots slots;
  HeadLayout heads;
};
struct EntityTeam {
  std::vector<EntityUnit> units;   // one per agent, agent order
  int radar_choices = 0;
  int jammer_choices = 0;
};
// Agent i's entity critic (rl/entity_net.h): where its own observation and action
// and each ally's lie in a replay row of `agents` (every agent's observation, then
// critic_obs floats, then every agent's action). Throws std::invalid_argument when
// a unit's slots do not match its agent.
EntityCriticShape entity_critic_shape(const std::vector<AgentSpec>& agents, const EntityTeam& team, int i,
                                      int critic_obs, int hidden, int width);

struct MaddpgConfig {
  Architecture arch = Architecture::Paper;
  int entity_width = 32;       // W of rl/entity_net.h (entity networks only)
  int update_agents = 0;       // entity networks: agents per type per update, 0 = all
  int hidden = 64;
  float actor_lr = 1e-4f;      // paper Table 2
  float critic_lr = 1e-3f;     // paper Table 2
  float tau = 0.01f;           // paper Table 2
  float grad_clip = 0.5f;      // public MADDPG code
  float logit_reg = 1e-3f;     // public MADDPG code
  float temperature = 1.0f;    // Gumbel-softmax temperature
  ClipMode clip_mode = ClipMode::GlobalNorm;  // see the header comment
  int max_batch = 256;         // largest batch update()/actor_forward() accept
  PriorityMode priority = PriorityMode::Mean;
  // Floats appended to every observation row that only the critics read (the
  // opponents' observations, docs/training.md "Critics that see the opponents");
  // actors read their own slices and never these.
  int critic_obs = 0;
  // > 0: residual actors on the expert action vector at the end of each
  // agent's observation (see the header comment); 0: plain actors.
  float residual_logit = 0.0f;
  // The actors alone, for a side that only acts (league and self-play opponents,
  // rl/opponents.h): no critics, targets, optimiser state or update workspaces,
  // so one per env costs an actor's parameters and its inference workspace.
  // update(), compute_gradients() and sync_targets() refuse such networks.
  bool actors_only = false;
  uint64_t seed = 1;
};

// Raw output whose tanh reaches exactly +-1 in float (the prior of a saturated command).
inline constexpr float kSaturatedPrior = 10.0f;
// raw += prior(expert_vec) for one row of agent `a` (residual actors).
void add_expert_prior(const AgentSpec& a, const float* expert_vec, float logit, float* raw);

// The batch update() reads (row-major, B rows). IS weights may be nullptr (all 1).
struct MaddpgBatch {
  int size = 0;
  const float* obs = nullptr;       // [B][total_obs]
  const float* actions = nullptr;   // [B][total_act]
  const float* returns = nullptr;   // [B][N] local n-step returns per agent
  const float* next_obs = nullptr;  // [B][total_obs]
  const float* discount = nullptr;  // [B]
  const float* weights = nullptr;   // [B]
};

struct UpdateStats {
  double critic_loss = 0;   // mean over agents of L_Q,i (IS-weighted)
  double actor_loss = 0;    // mean over agents of -mean Q (without regulariser)
  double mean_q = 0;        // mean over agents and rows of Q_i(o, a)
  double mean_abs_td = 0;   // mean of the global priority
};

struct AgentNets {
  // Mlp (paper) or EntityActor / EntityCritic (entity networks).
  std::unique_ptr<Network> actor, critic, target_actor, target_critic;
  Adam actor_opt, critic_opt;
  sim::Rng rng;             // Gumbel noise of this agent's actor update
};

class Maddpg {
 public:
  // pool may be nullptr (serial). Networks are initialised from cfg.seed.
  // Entity networks (cfg.arch == Entity) need `team` (one unit per agent, whose
  // slots and heads agree with the agent's sizes); std::invalid_argument otherwise.
  Maddpg(std::vector<AgentSpec> agents, const MaddpgConfig& cfg, WorkerPool* pool, EntityTeam team = {});
  ~Maddpg();
  Maddpg(const Maddpg&) = delete;
  Maddpg& operator=(const Maddpg&) = delete;

  int num_agents() const { return int(agents_.size()); }
  const std::vector<AgentSpec>& agents() const { return agents_; }
  const MaddpgConfig& config() const { return cfg_; }
  MaddpgConfig& mutable_config() { return cfg_; }
  // Floats per observation row: every agent's observation, then critic_obs.
  int total_obs() const { return total_obs_; }
  int total_act() const { return total_act_; }
  int obs_offset(int i) const { return obs_off_[size_t(i)]; }
  int act_offset(int i) const { return act_off_[size_t(i)]; }
  int critic_input() const { return total_obs_ + total_act_; }

  bool residual() const { return cfg_.residual_logit > 0.0f; }
  bool entity() const { return cfg_.arch == Architecture::Entity; }
  const EntityTeam& entity_team() const { return team_; }
  // The sets of agents that train one set of networks, in agent order: each agent
  // alone (paper networks), or each unit type (entity networks).
  const std::vector<std::vector<int>>& network_groups() const { return groups_; }
  // The agents sharing agent i's networks (its network group).
  const std::vector<int>& type_group(int i) const { return groups_[size_t(group_of_[size_t(i)])]; }
  // Entity networks: after writing one agent's tensors (a checkpoint, a transfer),
  // copies agent `from`'s networks, optimiser state and rng to every agent of its type.
  void share_from(int from);
  // Actor i on B contiguous observations [B][obs_i]: raw outputs [B][act_i]
  // (network + expert prior for residual actors; workspace of that actor,
  // valid until its next forward).
  const float* actor_forward(int i, const float* obs, int B);

  // One MADDPG update of every agent on the batch; writes the global priority
  // |delta| per row into priority_out [B] (may be nullptr).
  UpdateStats update(const MaddpgBatch& batch, float* priority_out);

  // The gradients of one update without applying them (a gradient-check seam):
  // the target pass, then per agent the critic loss gradient into
  // nets(i).critic.grads() and the actor loss gradient into nets(i).actor.grads(),
  // unclipped, both at the current parameters (update() steps the critic between
  // the two). Draws the same Gumbel noise from nets(i).rng as update() would.
  void compute_gradients(const MaddpgBatch& batch);

  // Target networks <- online networks (after init or behaviour cloning).
  void sync_targets();

  // Multiply-adds of the network passes one update() runs at batch B (GEMM work
  // only: bias, ReLU, heads and Adam are O(params) or O(B * outputs)). Per agent i:
  // target critic forward, critic forward + weight gradients + hidden-layer input
  // gradients, the actor-loss critic forward + dQ/d(a_i) (hidden layers and the
  // a_i columns of the first layer), actor forward + weight gradients; plus every
  // target actor's forward once. A FLOP figure is 2 x this. 0 for entity networks.
  double update_macs(int B) const;

  AgentNets& nets(int i) { return *nets_[size_t(i)]; }
  const AgentNets& nets(int i) const { return *nets_[size_t(i)]; }
  int64_t updates() const { return updates_; }
  void set_updates(int64_t u) { updates_ = u; }

 private:
  // Construction steps, in order (maddpg.cpp).
  void check_and_lay_out();
  void build_groups();
  void build_agent(int i);
  void target_pass(int j, const MaddpgBatch& b);
  void update_agent(int i, const MaddpgBatch& b);
  // Loss means and the new priorities over the agents an update trained.
  UpdateStats finish_update(const std::vector<int>& updated, int B, float* priority_out);
  void critic_gradients(int i, const MaddpgBatch& b);
  void actor_gradients(int i, const MaddpgBatch& b);
  void check_batch(const MaddpgBatch& b) const;
  void refuse_actors_only(const char* what) const;
  UpdateStats update_shared(const MaddpgBatch& b, float* priority_out);
  void step_shared(int g, bool actor);

  std::vector<AgentSpec> agents_;
  MaddpgConfig cfg_;
  EntityTeam team_;
  // network_groups(), each agent's group; entity networks: the agents of each group
  // updated this round, and per group the averaged gradient.
  std::vector<std::vector<int>> groups_;
  std::vector<int> group_of_;
  std::vector<std::vector<int>> chosen_;
  std::vector<int> chosen_all_;
  std::vector<int> all_agents_;  // 0..N-1 (the paper's update: every agent)
  std::vector<AlignedFloats> mean_grad_;
  WorkerPool* pool_ = nullptr;
  std::vector<std::unique_ptr<AgentNets>> nets_;
  std::vector<int> obs_off_, act_off_;
  int total_obs_ = 0, total_act_ = 0;
  int64_t updates_ = 0;

  // Workspace (sized for cfg_.max_batch at construction).
  // The critics read these in place (Mlp::forward_in_place): 64-byte aligned.
  AlignedFloats crit_in_;             // [B][D]  [o | a]
  AlignedFloats crit_next_in_;        // [B][D]  [o' | a']
  struct AgentWork {
    std::vector<float> obs;           // [B][obs_i]   o_i gathered
    std::vector<float> next_obs;      // [B][obs_i]   o'_i gathered
    AlignedFloats act_in;             // [B][D]       [o | a with a_i = mu_i(o_i)] (paper networks)
    std::vector<float> own_act;       // [B][act_i]   a_i = mu_i(o_i) for the entity critic
    std::vector<float> raw;           // [B][act_i]   actor pre-activations (the residual)
    std::vector<float> total;         // [B][act_i]   raw + expert prior (residual actors only)
    std::vector<float> soft;          // [B][act_i]   tanh | Gumbel-softmax y
    std::vector<float> d_raw;         // [B][act_i]
    std::vector<float> dq;            // [B]
    std::vector<float> td;            // [B]          delta = y - Q
    double critic_loss = 0, actor_loss = 0, mean_q = 0;
  };
  // Residual actors: actor_forward's output rows (network + prior), per agent.
  std::vector<std::vector<float>> forward_out_;
  std::vector<AgentWork> work_;
};

}  // namespace skyisle::rl
