// rl/adam.h — Adam (Kingma & Ba 2015) over a flat parameter buffer, with the
// optimizer state (first/second moments, step count) beside it (llm.c habit).
// Defaults beta1 0.9, beta2 0.999, eps 1e-8 (public MADDPG code: TF defaults);
// lr from the config (paper Table 2: actor 1e-4, critic 1e-3).
//
// Update (bias-corrected form, as PyTorch):  m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;
//   p -= lr * (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps).
// Gradient clipping (public MADDPG code clips at 0.5) happens inside step():
// by global L2 norm over the whole buffer, or per tensor (the TF code's
// tf.clip_by_norm on each variable) when segments are given.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace skyisle::rl {

enum class ClipMode : uint8_t { None = 0, GlobalNorm = 1, PerTensor = 2 };

struct AdamConfig {
  float lr = 1e-3f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
  ClipMode clip = ClipMode::GlobalNorm;
  float clip_norm = 0.5f;
};

// Scales g[0..n) so that its L2 norm is at most max_norm. Returns the norm
// before clipping (double accumulation). max_norm <= 0 leaves g unchanged.
float clip_grad_norm(float* g, size_t n, float max_norm);

class Adam {
 public:
  Adam() = default;
  Adam(size_t num_params, const AdamConfig& cfg);

  // Per-tensor clipping segments (sizes in floats, must sum to num_params);
  // used when cfg.clip == PerTensor.
  void set_segments(std::vector<size_t> sizes);

  // Clips grads in place (per cfg), then applies one Adam step to params.
  // Returns the gradient norm before clipping (global norm in every mode).
  float step(float* params, float* grads);

  AdamConfig& config() { return cfg_; }
  const AdamConfig& config() const { return cfg_; }
  size_t size() const { return m_.size(); }
  int64_t t() const { return t_; }

  // Serialisable state (checkpoints): moments [size()] and the step count.
  float* m() { return m_.data(); }
  float* v() { return v_.data(); }
  const float* m() const { return m_.data(); }
  const float* v() const { return v_.data(); }
  void set_t(int64_t t) { t_ = t; }
  void reset();

 private:
  AdamConfig cfg_;
  std::vector<float> m_, v_;
  std::vector<size_t> segments_;
  int64_t t_ = 0;
};

}  // namespace skyisle::rl
