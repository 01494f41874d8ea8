// rl/behaviour_cloning.h — the behaviour-cloning warm start (paper 2.2 (3)):
// collect demonstrations from a teacher acting for red (the rule-based teacher of
// paper 3.3, or a converged checkpoint whose episodes are kept when their task
// success is >= 75 %), then pre-train the actors by supervised learning:
//   L_i = mean (tanh(x_cont) - a*_cont)^2  +  sum_heads CE(logits_head, a*_head)
// (paper eq. BC loss: MSE on the continuous commands; cross-entropy on the
// discrete heads). Samples of dead units are skipped (their action is meaningless).
//
// DAgger (Ross, Gordon & Bagnell 2011; docs/training.md): the rule teacher keeps
// memory (tracks, a frequency model, a per-episode plan) that a memoryless actor
// cannot see, so states the clone reaches on its own drift away from the
// teacher's. collect_demonstrations can therefore let a `driver` (the clone) fly
// a share of the units' steps while the teacher still labels every state; the
// labelled states are aggregated and the actors re-trained on all of them.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "rl/actor_policy.h"
#include "rl/maddpg.h"
#include "rl/prioritized_replay.h"
#include "sim/policy/policy.h"
#include "sim/scenario/scenario.h"

namespace skyisle::rl {

struct Demonstrations {
  TeamSpec spec;
  std::vector<std::vector<float>> obs;      // per unit [S_u][obs_u]
  std::vector<std::vector<float>> target;   // per unit [S_u][act_u] (commands, one-hots)
  std::vector<std::vector<int>> labels;     // per unit [S_u][num_discrete]
  int episodes_run = 0, episodes_kept = 0;
  int64_t steps = 0;
  size_t samples(int u) const { return labels[size_t(u)].size() / size_t(std::max(1, spec.heads[size_t(u)].num_discrete)); }
};

struct DemoOptions {
  int episodes = 8;
  uint64_t seed = 1;
  // Episodes kept when success >= min_success; success of an episode = its
  // preservation rate, and 0 for a lost battle (ours: the paper does not define it).
  double min_success = 0.0;   // 0 keeps everything (the rule teacher); 0.75 for checkpoints
  // DAgger: when `driver` is set, each unit's executed action each step is the
  // teacher's with probability teacher_share, else the driver's (labels are
  // always the teacher's). Draws come from a stream seeded by `seed`.
  sim::Policy* driver = nullptr;
  double teacher_share = 1.0;
  // Rows written to the replay also carry the opponents' observations after
  // red's own (critics that see the opponents, TrainConfig::critic_opponent_obs).
  bool opponent_obs = false;
};

// Discrete heads by kind, for per-head imitation accuracy.
enum class HeadKind : int { Radar = 0, Jammer = 1, Attack = 2 };
inline constexpr int kHeadKinds = 3;
const char* head_kind_name(int kind);

// Appends the samples of `more` to `into` (same team spec).
void append_demonstrations(Demonstrations& into, const Demonstrations& more);

// Runs `teacher` for red against `blue` on the scenario (its max_steps applies).
// When `replay` is given, every step of kept episodes is also stored there as
// experience (stream 0), so the critics see the teacher's transitions (DDPGfD).
Demonstrations collect_demonstrations(const sim::Scenario& s, sim::Policy& teacher, sim::Policy& blue,
                                      const DemoOptions& opt, PrioritizedReplay* replay = nullptr);

struct BcReport {
  std::vector<double> epoch_loss;  // mean loss per epoch, over units
  double accuracy_before = 0;      // discrete-head imitation accuracy before training
  double accuracy_after = 0;
  // Per head kind (radar, jammer, attack), after training; -1 when absent.
  double head_accuracy[kHeadKinds] = {-1, -1, -1};
  double mse_before = 0, mse_after = 0;  // continuous heads
};

struct BcOptions {
  int epochs = 30;
  int batch = 256;
  float lr = 1e-3f;
  uint64_t seed = 1;
};

// Pre-trains every actor of m (unit u = agent u) on the demonstrations with its
// own Adam (the RL optimiser state is untouched), then copies actors to targets.
BcReport behaviour_clone(Maddpg& m, const Demonstrations& d, const BcOptions& opt);

// The BC loss of one actor on b rows (obs [b][obs], target [b][A], labels
// [b][num_discrete]) and its gradient, left in net.grads() (zeroed first):
// yb, db [b][A] and col [b] are scratch. The loss behaviour_clone minimises.
double bc_loss_gradient(Network& net, const HeadLayout& h, int A, const float* obs, const float* target,
                        const int* labels, int b, float* yb, float* db, int* col);

// The behaviour-cloning term of RL fine-tuning (docs/training.md; DAPG,
// Rajeswaran et al. 2018; TD3+BC, Fujimoto & Gu 2021), interleaved with the
// MADDPG updates: step() takes one Adam step (its own optimiser per actor, at
// lr) of every actor on `batch` samples drawn uniformly from the demonstrations.
//
// Self-imitation (Oh et al. 2018, "Self-Imitation Learning"; filtered behaviour
// cloning): with own_capacity > 0 the regulariser also keeps a ring of the
// learner's own unit-steps from episodes it won (add_own), labelled with the
// actions it actually flew, exploration included. A row of a batch is drawn
// from that ring with probability own_share once it holds samples, else from
// the teacher's labels. Cloning its own successful battles moves the policy
// towards the explored behaviour that won, beyond the teacher that taught it.
class BcRegulariser {
 public:
  BcRegulariser(Demonstrations d, const Maddpg& m, int batch, float lr, uint64_t seed, size_t own_capacity = 0,
                double own_share = 0.0);
  double step(Maddpg& m);  // mean BC loss over units, before the step
  const Demonstrations& demonstrations() const { return d_; }
  // One unit-step of agent u: its observation and the action vector it flew
  // (continuous commands, one-hot discrete blocks). Overwrites the oldest when full.
  void add_own(int u, const float* obs, const float* action_vec);
  size_t own_samples(int u) const { return own_count_[size_t(u)]; }
  int64_t own_added() const { return own_added_; }

 private:
  Demonstrations d_;
  Demonstrations own_;                  // ring storage, sized once to own_capacity
  size_t own_cap_ = 0;
  double own_share_ = 0.0;
  std::vector<size_t> own_next_, own_count_;
  int64_t own_added_ = 0;
  int batch_;
  sim::Rng rng_;
  std::vector<Adam> opts_;
  std::vector<float> xb_, tb_, yb_, db_;
  std::vector<int> lb_, col_;
};

// Fraction of discrete-head choices of the deterministic actors that match the
// teacher labels, and the MSE of the continuous commands, over all samples.
// head_accuracy (optional, kHeadKinds entries) gets the accuracy of each head kind.
void imitation_scores(Maddpg& m, const Demonstrations& d, double* accuracy, double* mse,
                      double* head_accuracy = nullptr);

}  // namespace skyisle::rl
