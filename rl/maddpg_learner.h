// rl/maddpg_learner.h — the paper's learner (Rainbow-MADDPG, paper 2.1 and
// Algorithm 1) behind the Learner interface: one team's MADDPG networks
// (rl/maddpg.h), its replay (uniform or PER, 1- or n-step, rl/prioritized_replay.h)
// with the sampled batch and new priorities, the exploration and sampling RNGs,
// and the update round of train_every env steps. Also the critic warm-up
// (critic_warmup_updates updates with the actors frozen, then thawed with fresh
// Adam moments) and, once the warm start (rl/warm_start.h) made them, the BC term
// stepped after each update and the self-imitation recorder.
//
// Red is built with the run's variant; a co-trained blue `maddpg` with
// Variant::Maddpg (the paper's opponent: standard MADDPG, no PER, 1-step).
#pragma once
#include <memory>
#include <string>

#include "rl/behaviour_cloning.h"
#include "rl/learner.h"
#include "rl/maddpg.h"
#include "rl/network_side.h"
#include "rl/prioritized_replay.h"
#include "rl/train_config.h"

namespace skyisle::rl {

class SelfImitation;

class MaddpgLearner final : public Learner {
 public:
  // salt: seeds the networks (mix_seed(seed, salt)), exploration (salt * 1000 + i)
  // and sampling (salt + 7); red 101, blue 202. expert: red's residual expert, "".
  MaddpgLearner(const TrainConfig& cfg, int team, Variant variant, uint64_t salt, const sim::Arena& arena,
                WorkerPool* pool, const std::string& expert);
  ~MaddpgLearner() override;

  int team() const override { return side_.team(); }
  const TeamSpec& spec() const override { return side_.spec(); }

  void begin_round(double progress) override;
  void begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed) override;
  void observe(int env, const sim::Arena& arena, bool final) override;
  void act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) override;
  void before_step(int env, const sim::Arena& arena) override;
  void add_transition(int env, const sim::Arena& arena) override;
  void end_episode(int env, const sim::Arena& arena) override;

  int64_t update_every() const override { return cfg_.train_every; }
  void update() override;
  LearnerLosses round_losses() const override;
  int64_t updates() const override { return maddpg_->updates(); }
  int64_t transitions_stored() const override { return int64_t(replay_->steps_added()); }

  void save_spec(SafetensorsWriter& w) const override;
  void check_spec(const SafetensorsFile& f, const std::string& path) const override;
  size_t buffer_bytes() const override;
  size_t full_buffer_bytes() const override;
  void save(SafetensorsWriter& w, bool with_buffer) const override;
  void load(const SafetensorsFile& f, bool with_buffer) override;

  void warm_start(const WarmStartSetup& setup, const MessageCallback& msg) override;
  std::vector<std::string> end_of_run_notes() const override;
  const Maddpg* actor_networks() const override { return maddpg_.get(); }

  Maddpg& nets() { return *maddpg_; }
  const Maddpg& nets() const { return *maddpg_; }
  const NetworkSide& side() const { return side_; }

 private:
  void critic_warmup(const MessageCallback& msg);
  void set_actor_lr(float lr);
  void thaw_actors();

  TrainConfig cfg_;  // the run's, with this learner's variant
  std::unique_ptr<Maddpg> maddpg_;
  NetworkSide side_;
  std::unique_ptr<PrioritizedReplay> replay_;
  ReplayBatchStorage batch_;
  std::vector<float> prio_;            // new priorities of the sampled batch
  std::vector<sim::Rng> explore_rng_;  // per agent
  sim::Rng sample_rng_;
  bool per_ = false;
  std::vector<float> rew_;             // [E][N] the step's rewards
  // Updates with frozen actors when no warm start ran them offline (red's
  // critic_warmup_updates; they count into updates()).
  int64_t frozen_actor_updates_ = 0;
  double progress_ = 0;
  double beta_ = 1;
  double aloss_ = 0, closs_ = 0, q_ = 0;  // sums over the round's updates
  int64_t round_updates_ = 0;
  std::unique_ptr<BcRegulariser> bc_term_;  // bc_reg_lr > 0: the BC term of fine-tuning
  std::unique_ptr<SelfImitation> sil_;      // sil_share > 0
};

}  // namespace skyisle::rl
