// rl/gae.cpp — see gae.h.
#include "rl/gae.h"

#include <cstddef>

namespace skyisle::rl {

void compute_gae(const GaeInput& in, float* advantage, float* target) {
  const int C = in.C;
  for (int c = 0; c < C; ++c) {
    const int len = in.len[c];
    if (len <= 0) continue;
    // Terminated: nothing follows; truncated: the final observation's value does.
    double next_v = in.end[c] == SegmentEnd::Terminated ? 0.0 : double(in.last_value[c]);
    double a = 0.0;
    for (int t = len - 1; t >= 0; --t) {
      const size_t k = size_t(t) * size_t(C) + size_t(c);
      const double v = double(in.value[k]);
      const double delta = double(in.reward[k]) + in.gamma * next_v - v;
      a = delta + in.gamma * in.lambda * a;
      advantage[k] = float(a);
      target[k] = float(a + v);
      next_v = v;
    }
  }
}

}  // namespace skyisle::rl
