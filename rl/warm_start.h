// rl/warm_start.h — the behaviour-cloning warm start of the rainbow variant
// (paper 2.2: the actors first imitate a teacher, then fine-tune with RL):
//   clone_teacher   demonstrations of the teacher (config bc_source: the rule
//                   policy or a checkpoint's red actors) against a scripted blue,
//                   stored in the replay too (DDPGfD), behaviour cloning on them,
//                   then DAgger rounds (rule teacher only: the clone flies, the
//                   teacher labels, aggregate, re-train; rl/behaviour_cloning.h);
//   make_bc_term    the BC regulariser of fine-tuning (bc_reg_lr > 0), which
//                   keeps the demonstrations;
//   SelfImitation   the learner's own won episodes (sil_share > 0) fed into the
//                   BC term's own ring.
// "Teacher" is the policy being cloned; "expert" stays the base policy of the
// residual actors (rl/actor_policy.h). The config keys keep their names (bc_*).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rl/behaviour_cloning.h"
#include "rl/learner.h"
#include "rl/maddpg.h"
#include "rl/network_side.h"
#include "rl/prioritized_replay.h"
#include "rl/train_config.h"
#include "sim/scenario/scenario.h"

namespace skyisle::rl {

// Behaviour cloning and DAgger of `nets` (the team of `side`) on the teacher's
// demonstrations; returns them for the BC term. demo_blue: the scripted policy
// the demonstrations face. Throws TrainError when no episode is good enough.
Demonstrations clone_teacher(const TrainConfig& cfg, const sim::Scenario& scenario, const std::string& demo_blue,
                             const NetworkSide& side, Maddpg& nets, PrioritizedReplay* replay,
                             const MessageCallback& msg);

// The BC term of fine-tuning, nullptr when bc_reg_lr = 0.
std::unique_ptr<BcRegulariser> make_bc_term(const TrainConfig& cfg, Demonstrations d, const Maddpg& nets);

// Self-imitation: the unit-steps of the episode in flight in each env
// (observations, flown action vectors, alive flags), sized once; a finished
// episode that passes sil_filter goes into the BC term's own ring.
class SelfImitation {
 public:
  SelfImitation(const TrainConfig& cfg, const NetworkSide& side, BcRegulariser& term);
  void begin_episode(int env) { len_[size_t(env)] = 0; }
  // Before env k steps: what the side observed and flew, and who was alive to fly it.
  void record_step(int env, const NetworkSide& side, const sim::Arena& arena);
  void keep_episode(int env, const NetworkSide& side, const sim::EpisodeMetrics& em);
  int episodes_kept() const { return episodes_; }

 private:
  int max_steps_ = 0;
  SilFilter filter_;
  BcRegulariser* term_ = nullptr;
  std::vector<std::vector<float>> obs_, act_;  // [E][max_steps * total]
  std::vector<std::vector<uint8_t>> alive_;    // [E][max_steps * N]
  std::vector<int> len_;
  int episodes_ = 0;
};

}  // namespace skyisle::rl
