// rl/gumbel_softmax.cpp — discrete/continuous action heads and losses.
#include "rl/gumbel_softmax.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skyisle::rl {

namespace {
// Stable softmax of z[0..K) / T into y.
inline void softmax_row(const float* z, int K, float T, float* y) {
  float mx = z[0];
  for (int k = 1; k < K; ++k) mx = std::max(mx, z[k]);
  const float inv_t = 1.0f / T;
  float s = 0.0f;
  for (int k = 0; k < K; ++k) {
    y[k] = std::exp((z[k] - mx) * inv_t);
    s += y[k];
  }
  const float inv = 1.0f / s;
  for (int k = 0; k < K; ++k) y[k] *= inv;
}
}  // namespace

void softmax_rows(const float* logits, int B, int K, int stride, float T, float* y, int y_stride) {
  for (int b = 0; b < B; ++b) softmax_row(logits + size_t(b) * stride, K, T, y + size_t(b) * y_stride);
}

void gumbel_softmax_sample(const float* logits, int B, int K, int stride, float T, sim::Rng& rng,
                           float* y, int y_stride) {
  for (int b = 0; b < B; ++b) {
    const float* l = logits + size_t(b) * stride;
    float* yr = y + size_t(b) * y_stride;
    // Perturbed logits in y (in place), then softmax: MADDPG's
    // softmax(logits - log(-log(u))). u is kept away from 0 so the logs are finite.
    for (int k = 0; k < K; ++k) {
      float u = rng.uniform();
      u = std::clamp(u, 1e-7f, 1.0f - 1e-7f);
      yr[k] = l[k] - std::log(-std::log(u));
    }
    softmax_row(yr, K, T, yr);
  }
}

void softmax_backward(const float* y, const float* dy, int B, int K, int stride, float T,
                      float* dlogits, int dl_stride, bool accumulate) {
  const float inv_t = 1.0f / T;
  for (int b = 0; b < B; ++b) {
    const float* yr = y + size_t(b) * stride;
    const float* dyr = dy + size_t(b) * stride;
    float* d = dlogits + size_t(b) * dl_stride;
    float dot = 0.0f;
    for (int k = 0; k < K; ++k) dot += dyr[k] * yr[k];
    for (int k = 0; k < K; ++k) {
      const float g = inv_t * yr[k] * (dyr[k] - dot);
      d[k] = accumulate ? d[k] + g : g;
    }
  }
}

int argmax(const float* v, int K) {
  int best = 0;
  for (int k = 1; k < K; ++k)
    if (v[k] > v[best]) best = k;
  return best;
}

void one_hot_argmax(const float* y, int B, int K, int stride, float* out, int out_stride) {
  for (int b = 0; b < B; ++b) {
    const int a = argmax(y + size_t(b) * stride, K);
    float* o = out + size_t(b) * out_stride;
    for (int k = 0; k < K; ++k) o[k] = (k == a) ? 1.0f : 0.0f;
  }
}

float softmax_cross_entropy(const float* logits, const int* targets, int B, int K, int stride,
                            float* dlogits, int dl_stride, float scale, bool accumulate) {
  double loss = 0.0;
  const float g_scale = scale / float(B);
  for (int b = 0; b < B; ++b) {
    const int t = targets[b];
    if (t < 0 || t >= K)
      throw std::invalid_argument("softmax_cross_entropy: target " + std::to_string(t) + " of row " +
                                  std::to_string(b) + " outside [0, " + std::to_string(K) + ")");
    const float* l = logits + size_t(b) * stride;
    float mx = l[0];
    for (int k = 1; k < K; ++k) mx = std::max(mx, l[k]);
    double s = 0.0;
    for (int k = 0; k < K; ++k) s += std::exp(double(l[k] - mx));
    const double log_z = double(mx) + std::log(s);
    loss += log_z - double(l[t]);
    if (dlogits) {
      float* d = dlogits + size_t(b) * dl_stride;
      for (int k = 0; k < K; ++k) {
        const float p = float(std::exp(double(l[k]) - log_z));
        const float g = (p - (k == t ? 1.0f : 0.0f)) * g_scale;
        d[k] = accumulate ? d[k] + g : g;
      }
    }
  }
  return float(loss / B);
}

float logit_regulariser(const float* logits, int B, int K, int stride, float coef, float* dlogits,
                        int dl_stride) {
  double s = 0.0;
  const float n = float(B) * float(K);
  const float g = 2.0f * coef / n;
  for (int b = 0; b < B; ++b) {
    const float* l = logits + size_t(b) * stride;
    float* d = dlogits ? dlogits + size_t(b) * dl_stride : nullptr;
    for (int k = 0; k < K; ++k) {
      s += double(l[k]) * double(l[k]);
      if (d) d[k] += g * l[k];
    }
  }
  return float(double(coef) * s / double(n));
}

void tanh_forward(const float* x, int B, int K, int stride, float* y, int y_stride) {
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < K; ++k) y[size_t(b) * y_stride + k] = std::tanh(x[size_t(b) * stride + k]);
}

void tanh_backward(const float* y, const float* dy, int B, int K, int stride, float* dx,
                   int dx_stride, bool accumulate) {
  for (int b = 0; b < B; ++b) {
    for (int k = 0; k < K; ++k) {
      const float yy = y[size_t(b) * stride + k];
      const float g = dy[size_t(b) * stride + k] * (1.0f - yy * yy);
      float& d = dx[size_t(b) * dx_stride + k];
      d = accumulate ? d + g : g;
    }
  }
}

float mse_loss(const float* pred, const float* target, int B, int K, int stride, int t_stride,
               float* dpred, int dp_stride, float scale, bool accumulate) {
  double s = 0.0;
  const float n = float(B) * float(K);
  const float g_scale = 2.0f * scale / n;
  for (int b = 0; b < B; ++b) {
    for (int k = 0; k < K; ++k) {
      const float e = pred[size_t(b) * stride + k] - target[size_t(b) * t_stride + k];
      s += double(e) * double(e);
      if (dpred) {
        float& d = dpred[size_t(b) * dp_stride + k];
        d = accumulate ? d + g_scale * e : g_scale * e;
      }
    }
  }
  return float(s / double(n));
}

}  // namespace skyisle::rl
