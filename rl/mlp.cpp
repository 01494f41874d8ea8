// rl/mlp.cpp — forward/backward of the flat-buffer MLP with Eigen maps.
// Shape legend (column-major Eigen views of row-major [B][features] buffers):
//   X_l   : [in_l  x B]  input of layer l (acts_[l])
//   Wc_l  : [in_l  x out_l] column-major view of W_l stored [out_l][in_l] row-major
//   Y_l   : [out_l x B]  = Wc_l^T X_l + b_l, ReLU unless l is the output layer
// Backward with delta_l = dL/dY_l (after the ReLU mask):
//   dWc_l += X_l delta_l^T,  db_l += rowsum(delta_l),  dX_l = Wc_l delta_l.
#include "rl/mlp.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace skyisle::rl {

using MatMap = Eigen::Map<Eigen::MatrixXf>;
using CMatMap = Eigen::Map<const Eigen::MatrixXf>;
using VecMap = Eigen::Map<Eigen::VectorXf>;
using CVecMap = Eigen::Map<const Eigen::VectorXf>;

Mlp::Mlp(const MlpShape& shape, int max_batch, int input_grad_cols)
    : FlatParamsNetwork(max_batch), shape_(shape) {
  if (shape.in <= 0 || shape.out <= 0 || max_batch <= 0)
    throw std::invalid_argument("Mlp: in, out and max_batch must be positive");
  dims_.push_back(shape.in);
  for (int h : shape.hidden) {
    if (h <= 0) throw std::invalid_argument("Mlp: hidden widths must be positive");
    dims_.push_back(h);
  }
  dims_.push_back(shape.out);
  int widest = 0;
  for (int l = 0; l + 1 < int(dims_.size()); ++l) {
    add_linear("layer" + std::to_string(l), dims_[l + 1], dims_[l]);
    w_off_.push_back(tensors_[tensors_.size() - 2].offset);
    b_off_.push_back(tensors_.back().offset);
  }
  input_grad_cols_ = input_grad_cols < 0 ? -1 : std::min(input_grad_cols, shape.in);
  for (size_t l = 1; l < dims_.size(); ++l) widest = std::max(widest, dims_[l]);
  widest = std::max(widest, input_grad_cols_ < 0 ? dims_[0] : input_grad_cols_);
  allocate_params();
  acts_.resize(dims_.size());
  for (size_t l = input_grad_cols_ < 0 ? 0 : 1; l < dims_.size(); ++l)
    acts_[l].assign(size_t(dims_[l]) * max_batch, 0.0f);
  delta_a_.assign(size_t(widest) * max_batch, 0.0f);
  delta_b_.assign(size_t(widest) * max_batch, 0.0f);
  workspace_floats_ = delta_a_.size() + delta_b_.size() + total_floats(acts_);
}

const float* Mlp::forward(const float* x, int batch) {
  if (batch <= 0 || batch > max_batch_)
    throw std::invalid_argument("Mlp::forward: batch " + std::to_string(batch) +
                                " outside [1, " + std::to_string(max_batch_) + "]");
  if (input_grad_cols_ >= 0)
    throw std::logic_error("Mlp::forward: a lean network keeps no input copy; use forward_in_place");
  std::memcpy(acts_[0].data(), x, sizeof(float) * size_t(dims_[0]) * batch);
  input_ = acts_[0].data();
  return run_forward(batch);
}

const float* Mlp::forward_in_place(const float* x, int batch) {
  if (batch <= 0 || batch > max_batch_)
    throw std::invalid_argument("Mlp::forward: batch " + std::to_string(batch) +
                                " outside [1, " + std::to_string(max_batch_) + "]");
  input_ = x;
  return run_forward(batch);
}

const float* Mlp::run_forward(int batch) {
  const int L = num_layers();
  for (int l = 0; l < L; ++l) {
    const int in = dims_[l], out = dims_[l + 1];
    CMatMap X(l == 0 ? input_ : acts_[l].data(), in, batch);
    CMatMap Wc(params_.data() + w_off_[l], in, out);
    CVecMap b(params_.data() + b_off_[l], out);
    MatMap Y(acts_[l + 1].data(), out, batch);
    Y.noalias() = Wc.transpose() * X;
    if (l + 1 < L)
      Y = (Y.colwise() + b).cwiseMax(0.0f);  // bias and ReLU in one pass (hidden layers)
    else
      Y.colwise() += b;
  }
  last_batch_ = batch;
  return acts_[L].data();
}

const float* Mlp::backward(const float* dout, int batch, bool accumulate_param_grads,
                           bool need_input_grad) {
  return backward_impl(dout, batch, accumulate_param_grads, need_input_grad, 0, dims_.empty() ? 0 : dims_[0]);
}

const float* Mlp::input_grad_range(const float* dout, int batch, int begin, int count) {
  if (begin < 0 || count <= 0 || begin + count > in())
    throw std::invalid_argument("Mlp::input_grad_range: columns [" + std::to_string(begin) + ", " +
                                std::to_string(begin + count) + ") outside [0, " + std::to_string(in()) + ")");
  return backward_impl(dout, batch, false, true, begin, count);
}

const float* Mlp::backward_impl(const float* dout, int batch, bool accumulate_param_grads,
                                bool need_input_grad, int begin, int count) {
  if (batch != last_batch_)
    throw std::invalid_argument("Mlp::backward: batch " + std::to_string(batch) +
                                " differs from the last forward (" + std::to_string(last_batch_) + ")");
  const int L = num_layers();
  if (need_input_grad && input_grad_cols_ >= 0 && count > input_grad_cols_)
    throw std::logic_error("Mlp::backward: " + std::to_string(count) + " input-gradient columns, this lean network "
                           "holds " + std::to_string(input_grad_cols_));
  float* bufs[2] = {delta_a_.data(), delta_b_.data()};
  // Work on an aligned copy of dout: Eigen's vectorised reductions (the bias row
  // sums) peel by alignment, so the caller's buffer address must not change bits.
  std::memcpy(bufs[1], dout, sizeof(float) * size_t(dims_[L]) * batch);
  const float* delta = bufs[1];  // dL/dY_l, already masked
  int next_buf = 0;
  for (int l = L - 1; l >= 0; --l) {
    const int in = dims_[l], out = dims_[l + 1];
    CMatMap D(delta, out, batch);
    CMatMap X(l == 0 ? input_ : acts_[l].data(), in, batch);
    CMatMap Wc(params_.data() + w_off_[l], in, out);
    if (accumulate_param_grads) {
      MatMap dW(grads_.data() + w_off_[l], in, out);
      VecMap db(grads_.data() + b_off_[l], out);
      dW.noalias() += X * D.transpose();
      db.noalias() += D.rowwise().sum();
    }
    if (l == 0 && !need_input_grad) return nullptr;
    float* dx = bufs[next_buf];
    next_buf ^= 1;
    if (l == 0 && (begin != 0 || count != in)) {
      // Only rows [begin, begin+count) of dX = Wc D (MADDPG: one agent's actions).
      MatMap dXs(dx, count, batch);
      dXs.noalias() = Wc.middleRows(begin, count) * D;
      return dx;
    }
    MatMap dX(dx, in, batch);
    dX.noalias() = Wc * D;
    if (l > 0) {
      // ReLU mask: X_l is the post-ReLU output of layer l-1, so X > 0 <=> active.
      dX = (X.array() > 0.0f).select(dX, 0.0f);
    }
    delta = dx;
  }
  return delta;
}

}  // namespace skyisle::rl
