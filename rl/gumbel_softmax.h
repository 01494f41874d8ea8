// rl/gumbel_softmax.h — action heads and their losses, as plain functions over
// row-major batches (llm.c habit). Shape legend: B = batch rows, K = choices of
// one discrete head, `stride` = floats per row of the enclosing buffer (the head
// occupies columns [0, K) of each row starting at the given pointer), so one
// actor output row [cont | radar | jammer | attack] can be processed head by head
// in place. No allocation anywhere.
//
// Discrete heads (public MADDPG code, SoftCategoricalPd): y = softmax((l + g)/T),
// g = -log(-log(u)), u ~ U(0,1), temperature T = 1 by default. The critic sees
// the soft y; the environment gets argmax (straight-through one-hot).
// Continuous heads: a = tanh(x) (+ exploration noise added by the caller).
#pragma once
#include <cstddef>
#include <cstdint>

#include "sim/world/random.h"

namespace skyisle::rl {

// y[b, k] = softmax(logits[b, :] / T)[k]. Numerically stable (max subtracted).
void softmax_rows(const float* logits, int B, int K, int stride, float T, float* y, int y_stride);

// Gumbel-softmax sample. logits, y: [B][K] with their strides. Draws B*K
// uniforms from rng in row-major order (deterministic given the rng state).
void gumbel_softmax_sample(const float* logits, int B, int K, int stride, float T,
                           sim::Rng& rng, float* y, int y_stride);

// Backward of y = softmax(z / T) for fixed noise: given y and dy = dL/dy,
// writes dL/dlogits = (1/T) * y * (dy - sum_k dy_k y_k)  (Jacobian-vector product).
// accumulate: += into dlogits instead of overwrite.
void softmax_backward(const float* y, const float* dy, int B, int K, int stride, float T,
                      float* dlogits, int dl_stride, bool accumulate = false);

// Index of the largest entry of v[0..K) (first one on ties).
int argmax(const float* v, int K);
// Straight-through one-hot: out[b, :] = one_hot(argmax(y[b, :])).
void one_hot_argmax(const float* y, int B, int K, int stride, float* out, int out_stride);

// Softmax cross-entropy for behaviour cloning: mean over the B rows of
// -log softmax(logits[b])[target[b]]. Writes dL/dlogits = (softmax - onehot) * scale / B
// (scale lets the caller weight heads); returns the mean loss (unscaled).
// Throws std::invalid_argument if a target is outside [0, K).
float softmax_cross_entropy(const float* logits, const int* targets, int B, int K, int stride,
                            float* dlogits, int dl_stride, float scale = 1.0f,
                            bool accumulate = false);

// Logit regulariser of the public MADDPG actor loss: L = coef * mean(l^2) over
// the B*K entries of the block; adds dL/dl = 2*coef*l/(B*K) into dlogits.
// Returns L. (MADDPG: coef 1e-3, over the whole actor output.)
float logit_regulariser(const float* logits, int B, int K, int stride, float coef,
                        float* dlogits, int dl_stride);

// Continuous heads: y = tanh(x) elementwise on a [B][K] block.
void tanh_forward(const float* x, int B, int K, int stride, float* y, int y_stride);
// dL/dx = dL/dy * (1 - y^2).
void tanh_backward(const float* y, const float* dy, int B, int K, int stride, float* dx,
                   int dx_stride, bool accumulate = false);

// Mean squared error over the B*K block: L = mean((pred - target)^2);
// writes dL/dpred = 2 (pred - target) * scale / (B*K). Returns L (unscaled).
float mse_loss(const float* pred, const float* target, int B, int K, int stride, int t_stride,
               float* dpred, int dp_stride, float scale = 1.0f, bool accumulate = false);

}  // namespace skyisle::rl
