// rl/mlp.h — a multilayer perceptron over ONE flat parameter buffer (llm.c habit):
// in -> h1 -> ... -> hk -> out, ReLU on hidden layers, linear output (paper 4.2:
// actors obs->64->64->actions, critics (all obs+actions)->64->64->1).
//
// Parameter layout (PyTorch nn.Linear order, so a checkpoint maps 1:1 onto
// torch state_dicts): for each layer l, first its weight W_l as [out_l][in_l]
// row-major (element (o,i) at W_l + o*in_l + i), then its bias b_l as [out_l].
// grads() has exactly the same layout. Activations are row-major [B][features].
//
// Init (public MADDPG code: tf.contrib.layers.fully_connected defaults):
// Glorot/Xavier uniform W ~ U(-a, a), a = sqrt(6 / (in + out)); biases zero.
//
// No allocation after construction: forward/backward work in a workspace sized
// for max_batch; calling them with batch > max_batch throws std::invalid_argument.
// Not thread-safe per object (workspace); distinct Mlp objects are independent.
#pragma once
#include <cstddef>
#include <string>
#include <vector>
#include <new>

#include "rl/aligned_allocator.h"
#include "rl/flat_params_network.h"
#include "sim/world/random.h"

namespace skyisle::rl {


struct MlpShape {
  int in = 0;
  std::vector<int> hidden = {64, 64};
  int out = 0;
};

class Mlp final : public FlatParamsNetwork {
 public:
  Mlp() = default;
  // input_grad_cols >= 0 makes a lean network for wide inputs (a centralised
  // critic reads every agent's observation and action): it keeps no copy of its
  // input (forward_in_place only; forward throws std::logic_error) and its
  // backward buffers hold at most input_grad_cols input-gradient columns, so its
  // workspace does not grow with the input width. -1: full workspace.
  Mlp(const MlpShape& shape, int max_batch, int input_grad_cols = -1);

  const MlpShape& shape() const { return shape_; }
  int in() const override { return shape_.in; }
  int out() const override { return shape_.out; }
  int num_layers() const { return int(dims_.size()) - 1; }
  // max_batch, workspace_floats (activations and backward buffers), tensors,
  // params, grads and init (Glorot, see the header comment): rl/flat_params_network.h.

  // x: [batch][in] row-major (copied into the workspace, so the caller may reuse
  // it). Returns the output [batch][out] row-major, valid until the next forward.
  const float* forward(const float* x, int batch) override;
  // The same without the copy: x is read in place, so it must stay valid and
  // unchanged until the backward of this batch (the update's critic inputs, 1 MB
  // per pass at 7 v 7, batch 256). Bit-identical to forward for a 64-byte
  // aligned x.
  const float* forward_in_place(const float* x, int batch) override;

  // dout: [batch][out] = dLoss/dOutput for the batch of the LAST forward (same
  // batch size). Accumulates dLoss/dParams into grads() (+=) when
  // accumulate_param_grads, and returns dLoss/dInput [batch][in] (workspace,
  // valid until the next forward/backward). The actor update uses
  // accumulate_param_grads=false on the critic to get dQ/d(actions) only.
  // need_input_grad=false skips the first layer's input gradient (returns nullptr);
  // the critic update does not need it, and it is 1/3 of a wide critic's backward.
  const float* backward(const float* dout, int batch, bool accumulate_param_grads = true,
                        bool need_input_grad = true) override;

  // dL/dInput restricted to input columns [begin, begin+count), as [batch][count]
  // row-major (workspace), without touching grads(). The MADDPG actor update needs
  // dQ/d(a_i) for one agent's action block only: ~count/in of the full cost.
  // Throws std::invalid_argument for a range outside [0, in).
  const float* input_grad_range(const float* dout, int batch, int begin, int count) override;

  // copy_params_from / soft_update_from: rl/network.h (same tensors or std::invalid_argument).

 private:
  MlpShape shape_;
  std::vector<int> dims_;            // in, hidden..., out
  std::vector<size_t> w_off_, b_off_;
  // Workspace: acts_[l] = input of layer l ([B][dims_[l]]), acts_.back() = output.
  std::vector<AlignedFloats> acts_;
  AlignedFloats delta_a_, delta_b_;  // ping-pong backward buffers, max width
  const float* input_ = nullptr;     // input of the last forward: acts_[0] or the caller's x
  int input_grad_cols_ = -1;         // lean network: most input-gradient columns; -1 = all
  const float* run_forward(int batch);
  const float* backward_impl(const float* dout, int batch, bool accumulate, bool input_grad,
                             int begin, int count);
};

}  // namespace skyisle::rl
