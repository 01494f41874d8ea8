// rl/adam.cpp — Adam with gradient clipping over flat buffers.
#include "rl/adam.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace skyisle::rl {

namespace {
double squared_norm(const float* g, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += double(g[i]) * double(g[i]);
  return s;
}
void scale(float* g, size_t n, float f) {
  for (size_t i = 0; i < n; ++i) g[i] *= f;
}
}  // namespace

float clip_grad_norm(float* g, size_t n, float max_norm) {
  const double norm = std::sqrt(squared_norm(g, n));
  // tf.clip_by_norm / torch clip_grad_norm_: t * clip / max(norm, clip).
  if (max_norm > 0.0f && norm > double(max_norm)) scale(g, n, float(double(max_norm) / norm));
  return float(norm);
}

Adam::Adam(size_t num_params, const AdamConfig& cfg)
    : cfg_(cfg), m_(num_params, 0.0f), v_(num_params, 0.0f) {}

void Adam::set_segments(std::vector<size_t> sizes) {
  if (std::accumulate(sizes.begin(), sizes.end(), size_t(0)) != m_.size())
    throw std::invalid_argument("Adam::set_segments: segment sizes do not sum to the parameter count");
  segments_ = std::move(sizes);
}

void Adam::reset() {
  std::fill(m_.begin(), m_.end(), 0.0f);
  std::fill(v_.begin(), v_.end(), 0.0f);
  t_ = 0;
}

float Adam::step(float* params, float* grads) {
  const size_t n = m_.size();
  float norm = 0.0f;
  switch (cfg_.clip) {
    case ClipMode::None:
      norm = float(std::sqrt(squared_norm(grads, n)));
      break;
    case ClipMode::GlobalNorm:
      norm = clip_grad_norm(grads, n, cfg_.clip_norm);
      break;
    case ClipMode::PerTensor: {
      if (segments_.empty()) throw std::logic_error("Adam::step: PerTensor clipping needs set_segments()");
      norm = float(std::sqrt(squared_norm(grads, n)));
      size_t off = 0;
      for (size_t s : segments_) {
        clip_grad_norm(grads + off, s, cfg_.clip_norm);
        off += s;
      }
      break;
    }
  }
  ++t_;
  const float b1 = cfg_.beta1, b2 = cfg_.beta2;
  const double bc1 = 1.0 - std::pow(double(b1), double(t_));
  const double bc2 = 1.0 - std::pow(double(b2), double(t_));
  const float step_size = float(double(cfg_.lr) / bc1);
  const float inv_sqrt_bc2 = float(1.0 / std::sqrt(bc2));
  float* m = m_.data();
  float* v = v_.data();
  for (size_t i = 0; i < n; ++i) {
    const float g = grads[i];
    m[i] = b1 * m[i] + (1.0f - b1) * g;
    v[i] = b2 * v[i] + (1.0f - b2) * g * g;
    params[i] -= step_size * m[i] / (std::sqrt(v[i]) * inv_sqrt_bc2 + cfg_.eps);
  }
  return norm;
}

}  // namespace skyisle::rl
