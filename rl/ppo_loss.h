// rl/ppo_loss.h — the PPO loss of MAPPO (Schulman et al. 2017, "Proximal Policy
// Optimization Algorithms", eq. 7 and 9; Yu et al. 2022, "The Surprising
// Effectiveness of PPO in Cooperative Multi-Agent Games", section 3 and
// appendix: value normalisation, value clipping) over a hybrid action, forward
// and backward over flat buffers (llm.c style): the gradients are w.r.t. the
// actor's raw head outputs, the type's log-std and the value prediction.
//
// The hybrid policy of one unit (rl/env_adapter.h HeadLayout of the raw row):
//   continuous  u_c ~ N(mu_c, exp(log_std_c)),  c < K = heads.continuous;
//               mu = raw[0..K) (no tanh on the mean), log_std a learned per-type
//               vector; the env flies tanh(u) (squashed). The log-probability is
//               that of u: log pi(tanh u) = log N(u) - sum log(1 - tanh(u)^2),
//               and the Jacobian term is the same under the old and the new
//               policy, so it cancels in the ratio and is left out; the entropy
//               bonus is the Gaussian's (pre-squash). Evaluation flies tanh(mu)
//               (rl/env_adapter.h deterministic_action), the squashed mode.
//   discrete    one categorical per present head (radar, jammer, attack), softmax
//               of its logits; choice = the index sampled.
//   log pi      = sum_c log N(u_c; mu_c, s_c) + sum_d log softmax(l_d)[choice_d]
//
// Shape legend: B rows (agent-steps of one unit type), A = heads.size, K =
// heads.continuous, D = 3 discrete slots (layout order; absent heads: choice -1).
// Per row, with Â = (adv - mean) / (std + 1e-8) (advantages normalised over the
// whole round, AdvantageStats), r = exp(log pi - old_logp):
//   L_pi  = -min(r Â, clip(r, 1 - clip, 1 + clip) Â)
//   L_v   = 0.5 max((v - R)^2, (v_old + clip(v - v_old, -vc, vc) - R)^2)   vc = value_clip > 0
//           0.5 (v - R)^2                                                 value_clip = 0
//           (v, v_old, R: normalised by the running value normaliser, rl/value_normaliser.h)
//   H     = sum_c (0.5 log(2 pi e) + log s_c) + sum_d -sum_j p_j log p_j
//   L     = scale * sum_b (L_pi + value_coef L_v - entropy_coef H)
// scale = 1 / (rows of the minibatch): a minibatch may be evaluated in chunks.
#pragma once
#include <cstddef>
#include <cstdint>

#include "rl/env_adapter.h"
#include "sim/world/random.h"

namespace skyisle::rl {

inline constexpr int kPpoDiscreteSlots = 3;

struct PpoLossConfig {
  float clip = 0.2f;          // epsilon of the clipped surrogate
  float value_clip = 0.2f;    // 0: unclipped value loss
  float value_coef = 1.0f;
  float entropy_coef = 0.01f;
};

struct AdvantageStats {
  double mean = 0, std = 1;
};
// Mean and (population) std-dev of n advantages.
AdvantageStats advantage_stats(const float* adv, int64_t n);

struct PpoRows {
  int B = 0;
  const float* raw = nullptr;        // [B][A] actor outputs: means | logits
  const float* log_std = nullptr;    // [K]
  const float* u = nullptr;          // [B][K] pre-tanh samples flown
  const int32_t* choice = nullptr;   // [B][D]
  const float* old_logp = nullptr;   // [B]
  const float* adv = nullptr;        // [B] advantages as GAE gave them
  const float* value = nullptr;      // [B] value predictions (normalised)
  const float* old_value = nullptr;  // [B] the rollout's predictions (normalised)
  const float* target = nullptr;     // [B] value targets (normalised)
};

// Sums over the rows (times scale for the losses; plain sums for the rest).
struct PpoLossStats {
  double policy = 0, value = 0, entropy = 0;  // scale * sum of L_pi, L_v, H
  double clipped = 0;                         // rows whose ratio was clipped
  double approx_kl = 0;                       // sum of old_logp - log pi
};

// Forward and backward of L: writes d_raw [B][A] and d_value [B], adds
// d_log_std [K]; returns L (its part of the minibatch) and adds to *stats.
// rows.value == nullptr: the policy part alone (L without value_coef L_v; the
// value rows and d_value are not read or written), for a learner that trains
// the value network as a task of its own (ppo_value_loss below); the two parts
// give the same gradients as one call.
double ppo_loss(const HeadLayout& h, const PpoLossConfig& cfg, const PpoRows& rows, AdvantageStats adv,
                float scale, float* d_raw, float* d_log_std, float* d_value, PpoLossStats* stats);

// The value part alone: writes d_value [B] = scale value_coef dL_v/dv, returns
// scale value_coef sum L_v and adds scale sum L_v to stats->value.
double ppo_value_loss(const PpoLossConfig& cfg, int B, const float* value, const float* old_value,
                      const float* target, float scale, float* d_value, PpoLossStats* stats);

// log pi of one row's sample (u [K], choice [D]) under raw [A] and log_std [K].
double hybrid_log_prob(const HeadLayout& h, const float* raw, const float* log_std, const float* u,
                       const int32_t* choice);
// Samples u ~ N(mu, s) and each present head's choice from its softmax, in a
// fixed order from `rng` (determinism); returns log pi of the sample.
double sample_hybrid(const HeadLayout& h, const float* raw, const float* log_std, sim::Rng& rng, float* u,
                     int32_t* choice);
// The action vector the env flies (rl/env_adapter.h layout): tanh(u) and one-hots.
void hybrid_action_vector(const HeadLayout& h, const float* u, const int32_t* choice, float* action_vec);

}  // namespace skyisle::rl
