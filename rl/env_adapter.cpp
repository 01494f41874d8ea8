// rl/env_adapter.cpp — see env_adapter.h for the row layout.
#include "rl/env_adapter.h"

#include <algorithm>
#include <cmath>

#include "rl/gumbel_softmax.h"

namespace skyisle::rl {

HeadLayout make_head_layout(const sim::ActionLayout& a, sim::UavType type) {
  HeadLayout h;
  h.continuous = a.continuous;
  int off = h.continuous;
  h.radar = {off, a.radar_choices};
  off += a.radar_choices;
  if (type == sim::UavType::Fighter) {
    if (a.jammer_choices > 0) {
      h.jammer = {off, a.jammer_choices};
      off += a.jammer_choices;
    }
    if (a.attack_choices > 0) {
      h.attack = {off, a.attack_choices};
      off += a.attack_choices;
    }
  }
  h.size = off;
  for (const HeadBlock* b : {&h.radar, &h.jammer, &h.attack})
    if (b->size > 0) h.discrete[size_t(h.num_discrete++)] = *b;
  return h;
}

void deterministic_action(const HeadLayout& h, const float* raw, float* out) {
  for (int c = 0; c < h.continuous; ++c) out[c] = std::tanh(raw[c]);
  for (int d = 0; d < h.num_discrete; ++d) {
    const HeadBlock& b = h.discrete[size_t(d)];
    int k = argmax(raw + b.offset, b.size);
    std::fill(out + b.offset, out + b.offset + b.size, 0.0f);
    out[b.offset + k] = 1.0f;
  }
}

void exploratory_action(const HeadLayout& h, const float* raw, float noise_std, float temperature,
                        float explore_random, sim::Rng& rng, float* out) {
  for (int c = 0; c < h.continuous; ++c) {
    float v = std::tanh(raw[c]);
    if (noise_std > 0) v += noise_std * rng.normal();
    out[c] = std::clamp(v, -1.0f, 1.0f);
  }
  for (int d = 0; d < h.num_discrete; ++d) {
    const HeadBlock& b = h.discrete[size_t(d)];
    // The Gumbel sample is written into `out` and then made one-hot in place.
    gumbel_softmax_sample(raw + b.offset, 1, b.size, b.size, temperature, rng, out + b.offset,
                          b.size);
    int k = argmax(out + b.offset, b.size);
    if (explore_random > 0 && rng.uniform() < explore_random) k = int(rng.below(uint32_t(b.size)));
    std::fill(out + b.offset, out + b.offset + b.size, 0.0f);
    out[b.offset + k] = 1.0f;
  }
}

sim::UavAction to_uav_action(const HeadLayout& h, const float* v) {
  sim::UavAction a;
  a.roll_rate = h.continuous > 0 ? std::clamp(v[0], -1.0f, 1.0f) : 0.0f;
  a.thrust = h.continuous > 1 ? std::clamp(v[1], -1.0f, 1.0f) : 0.0f;
  a.radar = h.radar.size > 0 ? int16_t(argmax(v + h.radar.offset, h.radar.size)) : 0;
  a.jammer = h.jammer.size > 0 ? int16_t(argmax(v + h.jammer.offset, h.jammer.size)) : 0;
  a.attack = h.attack.size > 0 ? int16_t(argmax(v + h.attack.offset, h.attack.size)) : 0;
  return a;
}

void from_uav_action(const HeadLayout& h, const sim::UavAction& a, float* v) {
  std::fill(v, v + h.size, 0.0f);
  if (h.continuous > 0) v[0] = std::clamp(a.roll_rate, -1.0f, 1.0f);
  if (h.continuous > 1) v[1] = std::clamp(a.thrust, -1.0f, 1.0f);
  auto put = [&](const HeadBlock& b, int idx) {
    if (b.size <= 0) return;
    v[b.offset + std::clamp(idx, 0, b.size - 1)] = 1.0f;
  };
  put(h.radar, a.radar);
  put(h.jammer, a.jammer);
  put(h.attack, a.attack);
}

}  // namespace skyisle::rl
