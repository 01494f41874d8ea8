// rl/ppo_loss.cpp — see ppo_loss.h.
#include "rl/ppo_loss.h"

#include <algorithm>
#include <cmath>

namespace skyisle::rl {
namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;   // 0.5 log(2 pi)
constexpr double kHalfLog2PiE = 1.41893853320467274178;  // 0.5 log(2 pi e)

// Softmax of one head into p (double), returns log-sum-exp.
double softmax(const float* l, int n, double* p) {
  double mx = l[0];
  for (int j = 1; j < n; ++j) mx = std::max(mx, double(l[j]));
  double s = 0;
  for (int j = 0; j < n; ++j) s += (p[j] = std::exp(double(l[j]) - mx));
  for (int j = 0; j < n; ++j) p[j] /= s;
  return mx + std::log(s);
}

constexpr int kMaxHead = 512;  // largest discrete head (attack: enemies + 1)

}  // namespace

AdvantageStats advantage_stats(const float* adv, int64_t n) {
  AdvantageStats s;
  if (n <= 0) return s;
  double sum = 0;
  for (int64_t i = 0; i < n; ++i) sum += adv[i];
  s.mean = sum / double(n);
  double var = 0;
  for (int64_t i = 0; i < n; ++i) var += (adv[i] - s.mean) * (adv[i] - s.mean);
  s.std = std::sqrt(var / double(n));
  return s;
}

namespace {

// log pi of one row (u [K], choice [D]) under raw [A] and log_std [K], keeping
// each present head's softmax in p (head d at p + heads[d].offset - first offset,
// i.e. packed in layout order): ppo_loss reads the same probabilities again.
double log_prob_keeping_softmax(const HeadLayout& h, const float* raw, const float* log_std, const float* u,
                                const int32_t* choice, double* p) {
  double lp = 0;
  for (int c = 0; c < h.continuous; ++c) {
    const double z = (double(u[c]) - raw[c]) / std::exp(double(log_std[c]));
    lp += -0.5 * z * z - log_std[c] - kHalfLog2Pi;
  }
  for (int d = 0; d < h.num_discrete; ++d) {
    const HeadBlock& b = h.discrete[size_t(d)];
    const double lse = softmax(raw + b.offset, b.size, p);
    lp += double(raw[b.offset + choice[d]]) - lse;
    p += b.size;
  }
  return lp;
}

// Room for every discrete head's probabilities of one row.
constexpr int kMaxHeads = kPpoDiscreteSlots * kMaxHead;

}  // namespace

double hybrid_log_prob(const HeadLayout& h, const float* raw, const float* log_std, const float* u,
                       const int32_t* choice) {
  double p[kMaxHeads];
  return log_prob_keeping_softmax(h, raw, log_std, u, choice, p);
}

// The sum runs as hybrid_log_prob's (continuous terms, then the heads in order),
// with each head's log-sum-exp from the softmax the sample was drawn from.
double sample_hybrid(const HeadLayout& h, const float* raw, const float* log_std, sim::Rng& rng, float* u,
                     int32_t* choice) {
  for (int c = 0; c < h.continuous; ++c) u[c] = raw[c] + std::exp(log_std[c]) * rng.normal();
  double p[kMaxHead], lse[kPpoDiscreteSlots];
  for (int d = 0; d < kPpoDiscreteSlots; ++d) choice[d] = -1;
  for (int d = 0; d < h.num_discrete; ++d) {
    const HeadBlock& b = h.discrete[size_t(d)];
    lse[d] = softmax(raw + b.offset, b.size, p);
    const double x = rng.uniform_double();
    double acc = 0;
    int j = 0;
    for (; j < b.size - 1; ++j)
      if (x < (acc += p[j])) break;
    choice[d] = j;
  }
  double lp = 0;
  for (int c = 0; c < h.continuous; ++c) {
    const double z = (double(u[c]) - raw[c]) / std::exp(double(log_std[c]));
    lp += -0.5 * z * z - log_std[c] - kHalfLog2Pi;
  }
  for (int d = 0; d < h.num_discrete; ++d) lp += double(raw[h.discrete[size_t(d)].offset + choice[d]]) - lse[d];
  return lp;
}

void hybrid_action_vector(const HeadLayout& h, const float* u, const int32_t* choice, float* av) {
  std::fill(av, av + h.size, 0.0f);
  for (int c = 0; c < h.continuous; ++c) av[c] = std::tanh(u[c]);
  for (int d = 0; d < h.num_discrete; ++d) av[h.discrete[size_t(d)].offset + choice[d]] = 1.0f;
}

namespace {

// L_v of one row and dL_v / dv (rl/ppo_loss.h); v, vo, R normalised.
double value_loss_row(const PpoLossConfig& cfg, double v, double vo, double R, double* g_v) {
  if (cfg.value_clip > 0) {
    const double vc = vo + std::clamp(v - vo, -double(cfg.value_clip), double(cfg.value_clip));
    const double e1 = (v - R) * (v - R), e2 = (vc - R) * (vc - R);
    if (e1 >= e2) {
      *g_v = v - R;
      return 0.5 * e1;
    }
    const bool inside = std::abs(v - vo) < double(cfg.value_clip);
    *g_v = inside ? vc - R : 0.0;
    return 0.5 * e2;
  }
  *g_v = v - R;
  return 0.5 * (v - R) * (v - R);
}

}  // namespace

double ppo_value_loss(const PpoLossConfig& cfg, int B, const float* value, const float* old_value,
                      const float* target, float scale, float* d_value, PpoLossStats* stats) {
  double total = 0;
  for (int b = 0; b < B; ++b) {
    double g_v = 0;
    const double l_v = value_loss_row(cfg, value[b], old_value[b], target[b], &g_v);
    d_value[b] = float(scale * cfg.value_coef * g_v);
    total += scale * cfg.value_coef * l_v;
    if (stats) stats->value += scale * l_v;
  }
  return total;
}

double ppo_loss(const HeadLayout& h, const PpoLossConfig& cfg, const PpoRows& r, AdvantageStats adv, float scale,
                float* d_raw, float* d_log_std, float* d_value, PpoLossStats* stats) {
  const int A = h.size, K = h.continuous;
  const double eps = cfg.clip, inv_std = 1.0 / (adv.std + 1e-8);
  double total = 0;
  double probs[kMaxHeads], logs[kMaxHead];
  double gls[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // d/d log_std, K <= 8
  for (int b = 0; b < r.B; ++b) {
    const float* x = r.raw + size_t(b) * A;
    float* dx = d_raw + size_t(b) * A;
    const int32_t* ch = r.choice + size_t(b) * kPpoDiscreteSlots;
    const double lp = log_prob_keeping_softmax(h, x, r.log_std, r.u + size_t(b) * K, ch, probs);
    const double ratio = std::exp(lp - r.old_logp[b]);
    const double a = (r.adv[b] - adv.mean) * inv_std;
    const double unclipped = ratio * a, clipped = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * a;
    const bool clip_active = clipped < unclipped;  // min picks the clipped term: no gradient
    const double l_pi = -std::min(unclipped, clipped);
    const double g_lp = clip_active ? 0.0 : -a * ratio;  // dL_pi / d log pi
    // Entropy and the gradients of g_lp * log pi - entropy_coef * H.
    double ent = 0;
    for (int c = 0; c < K; ++c) {
      const double s = std::exp(double(r.log_std[c]));
      const double z = (double(r.u[size_t(b) * K + c]) - x[c]) / s;
      ent += kHalfLog2PiE + r.log_std[c];
      dx[c] = float(scale * g_lp * z / s);
      gls[c] += scale * (g_lp * (z * z - 1.0) - cfg.entropy_coef);
    }
    const double* p = probs;
    for (int d = 0; d < h.num_discrete; p += h.discrete[size_t(d)].size, ++d) {
      const HeadBlock& hb = h.discrete[size_t(d)];
      for (int j = 0; j < hb.size; ++j) logs[j] = p[j] > 0 ? std::log(p[j]) : 0.0;
      double hd = 0;
      for (int j = 0; j < hb.size; ++j)
        if (p[j] > 0) hd -= p[j] * logs[j];
      ent += hd;
      for (int j = 0; j < hb.size; ++j) {
        const double lpj = logs[j];
        const double dH = -p[j] * (lpj + hd);  // dH/dl_j
        const double dlp = (j == ch[d] ? 1.0 : 0.0) - p[j];
        dx[hb.offset + j] = float(scale * (g_lp * dlp - cfg.entropy_coef * dH));
      }
    }
    // The value loss on normalised values (none in the policy part alone).
    double l_v = 0;
    if (r.value) {
      double g_v = 0;
      l_v = value_loss_row(cfg, r.value[b], r.old_value[b], r.target[b], &g_v);
      d_value[b] = float(scale * cfg.value_coef * g_v);
    }
    total += scale * (l_pi + cfg.value_coef * l_v - cfg.entropy_coef * ent);
    if (stats) {
      stats->policy += scale * l_pi;
      stats->value += scale * l_v;
      stats->entropy += scale * ent;
      stats->clipped += clip_active ? 1.0 : 0.0;
      stats->approx_kl += r.old_logp[b] - lp;
    }
  }
  for (int c = 0; c < K; ++c) d_log_std[c] += float(gls[c]);
  return total;
}

}  // namespace skyisle::rl
