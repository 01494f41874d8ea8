// rl/mappo_learner.h — MAPPO (Yu et al. 2022, "The Surprising Effectiveness of
// PPO in Cooperative Multi-Agent Games") behind the Learner interface
// (rl/learner.h): on-policy PPO (rl/ppo_loss.h) with a centralized value
// function, parameters shared per unit type, GAE (rl/gae.h) and value
// normalisation (rl/value_normaliser.h), learning from scratch (no warm start).
//
// Networks: the entity networks (rl/entity_net.h), held in a Maddpg object as the
// container of one shared set per unit type (rl/maddpg.h "Entity networks"), so
// checkpoints keep the MADDPG tensor names and `eval`, `policy export` and the
// transfer across team sizes read them unchanged:
//   actor   EntityActor: Gaussian means (pre-tanh) | radar, jammer, attack logits;
//           a learned per-type log-std vector beside it (rl/ppo_loss.h: squashed
//           Gaussian, the env flies tanh(u), evaluation tanh(mean)).
//   value   the agent's EntityCritic read as V_i(s): its joint row holds every
//           unit's observation and ZERO action columns, so it is a function of the
//           state only — MAPPO's agent-specific global state (Yu et al. 2022,
//           section 4 "Input representation"): the whole team as this unit sees
//           it (its own slots, every ally's own block, its enemy slots). Per type
//           one set of tensors; one output, a normalised value.
// Rounds: each env flies one episode per round (rl/rollout.h), so the storage
// holds [T = max_steps][E] steps, sized once at construction; act() stores the
// team's observations and each agent's sample and log-probability (the actors
// only: batch = the type's units x active envs), add_transition() its reward and,
// for a truncated episode, the value of the final observation (rl/gae.h). The
// whole training runs in end_round(): the values V_i(s_t) of every stored step in
// batches of max_batch (the value networks do not move during the rollout), GAE, the value normaliser, advantages
// normalised over the round, then ppo_epochs passes of ppo_minibatches shuffled
// minibatches of steps; per type, one Adam step of the actor, the value network
// and the log-std on the mean gradient over every agent of the type at those
// steps (tasks: per type the policy part, per agent the value part;
// deterministic for any thread count).
// Own RNGs: per agent the action sampler (mix_seed(seed, salt * 1000 + i)), and
// the minibatch shuffle (mix_seed(seed, salt + 7)). Checkpoints are taken between
// rounds, when the storage is empty, so no buffer is saved (buffer_bytes() = 0)
// and a resume is bit-exact.
// init_from: the start from another run's entity networks (any team size; see
// warm_start), the curriculum over team sizes of docs/training.md "From scratch".
// Death masking: a unit's stream ends at the first step it starts dead (see
// end_round). Not modelled yet: episodes are not split into shorter rollouts.
#pragma once
#include <memory>
#include <vector>

#include "rl/adam.h"
#include "rl/gae.h"
#include "rl/learner.h"
#include "rl/maddpg.h"
#include "rl/network_side.h"
#include "rl/ppo_loss.h"
#include "rl/train_config.h"
#include "rl/value_normaliser.h"

namespace skyisle::rl {

// Bytes of the round storage MappoLearner sizes at construction for this team
// (rl/memory_plan.cpp counts them in place of a replay).
double mappo_storage_bytes(const TeamSpec& spec, const TrainConfig& cfg);

class MappoLearner final : public Learner {
 public:
  // Throws ConfigError unless cfg.arch is entity.
  MappoLearner(const TrainConfig& cfg, int team, uint64_t salt, const sim::Arena& arena, WorkerPool* pool);
  ~MappoLearner() override;

  int team() const override { return side_.team(); }
  const TeamSpec& spec() const override { return side_.spec(); }

  void begin_round(double progress) override;
  void begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed) override;
  void observe(int env, const sim::Arena& arena, bool final) override;
  void act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) override;
  void add_transition(int env, const sim::Arena& arena) override;
  // init_from (when set): the networks, and what else the file holds of a MAPPO
  // run (log-std, value normaliser), from another run's entity networks.
  void warm_start(const WarmStartSetup& setup, const MessageCallback& msg) override;

  int64_t update_every() const override { return 0; }
  void update() override {}
  void end_round() override;
  LearnerLosses round_losses() const override;
  int64_t updates() const override { return nets_->updates(); }
  int64_t transitions_stored() const override { return stored_; }

  void save_spec(SafetensorsWriter& w) const override;
  void check_spec(const SafetensorsFile& f, const std::string& path) const override;
  size_t buffer_bytes() const override { return 0; }
  size_t full_buffer_bytes() const override { return 0; }
  void save(SafetensorsWriter& w, bool with_buffer) const override;
  void load(const SafetensorsFile& f, bool with_buffer) override;
  const Maddpg* actor_networks() const override { return nets_.get(); }

  Maddpg& nets() { return *nets_; }
  const std::vector<float>& log_std(int group) const { return types_[size_t(group)].log_std; }
  // Round storage, for tests: step s = t * E + env, agent i.
  float stored_value(int t, int env, int i) const { return vpred_[idx(t, env) * size_t(N_) + size_t(i)]; }
  float stored_reward(int t, int env, int i) const { return reward_[idx(t, env) * size_t(N_) + size_t(i)]; }
  float stored_target(int t, int env, int i) const { return ret_[idx(t, env) * size_t(N_) + size_t(i)]; }
  int stored_steps(int env) const { return steps_[size_t(env)]; }
  // Steps of agent i's stream in env k after end_round (its death ends it).
  int stream_steps(int env, int i) const { return len_[size_t(env) * size_t(N_) + size_t(i)]; }
  const float* stored_obs(int t, int env) const { return rows_.data() + idx(t, env) * size_t(RO_); }
  const ValueNormaliser& value_normaliser() const { return vnorm_; }

 private:
  size_t idx(int t, int env) const { return size_t(t) * size_t(E_) + size_t(env); }
  // Whether step s = t * E + env of agent i trains (within its stream: alive).
  bool live(int32_t s, int i) const {
    return int(s / E_) < len_[size_t(s % E_) * size_t(N_) + size_t(i)];
  }
  // The values V_i (normalised) of the B critic rows at `rows` [B][D] for agent i.
  const float* values(int i, const float* rows, int B);
  // The update of one minibatch (end_round): per type the policy part, per agent
  // the value part (its worker's scratch), then per type the Adam steps.
  struct ValueScratch {
    std::vector<float> rows;                   // [max_b][D]
    std::vector<float> vold, target, d_value;  // [max_b]
  };
  void train_policy(int g, const int32_t* steps, int count);
  void train_value(int i, const int32_t* steps, int count, ValueScratch& vs);
  void step_type(int g);

  TrainConfig cfg_;
  WorkerPool* pool_ = nullptr;
  std::unique_ptr<Maddpg> nets_;
  NetworkSide side_;
  PpoLossConfig loss_;
  int N_ = 0, E_ = 0, T_ = 0, D_ = 0, RO_ = 0, K_ = 2, max_b_ = 1, uavs_ = 0, team_base_ = 0;
  AdvantageStats adv_stats_;
  struct TypeState {
    std::vector<float> log_std, d_log_std;
    Adam opt;
    // Work buffers of this type's acting and policy update (sized once).
    std::vector<float> obs;        // [max_b][O]
    std::vector<float> d_raw;      // [max_b][A]
    std::vector<float> u, logp, adv;  // [max_b][K], [max_b] ...
    std::vector<int32_t> choice;   // [max_b][3]
    PpoLossStats stats;            // of the last minibatch: policy and entropy, the value summed in step_type
  };
  std::vector<TypeState> types_;
  std::vector<int> update_tasks_;            // -1 - g: type g's policy part; i >= 0: agent i's value part
  std::vector<ValueScratch> value_scratch_;  // one per worker
  std::vector<PpoLossStats> value_stats_;    // [N] of the last minibatch
  std::vector<int> live_rows_;               // [G] of the last minibatch
  std::vector<int> group_of_;
  // Round storage [T][E] steps (x N agents where per agent), sized once.
  std::vector<float> rows_;        // [T][E][RO] the team's observations (a critic row without its zero actions)
  std::vector<float> u_;           // [T][E][N][K]
  std::vector<int32_t> choice_;    // [T][E][N][3]
  std::vector<float> logp_, vpred_, reward_, vden_, adv_, ret_, target_;  // [T][E][N]
  std::vector<float> last_value_;  // [E][N]
  std::vector<int> len_;           // [E][N]
  std::vector<SegmentEnd> end_;    // [E][N]
  std::vector<int> steps_;         // [E] steps stored this round
  std::vector<float> final_row_;   // [D]
  std::vector<float> scratch_;     // [T][E][N] the round's targets, end to end
  std::vector<int32_t> order_;     // [T][E] the round's steps, shuffled per epoch
  std::vector<sim::Rng> act_rng_;  // per agent
  sim::Rng sample_rng_;
  ValueNormaliser vnorm_;
  int64_t stored_ = 0;
  double ploss_ = 0, vloss_ = 0, ent_ = 0, mean_v_ = 0;
  int64_t round_updates_ = 0;
};

}  // namespace skyisle::rl
