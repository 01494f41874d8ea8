// rl/flat_params_network.h — what the paper MLP (rl/mlp.h) and the entity
// networks (rl/entity_net.h) store alike: Linear tensors (weight [out][in]
// row-major, then bias [out]; PyTorch nn.Linear order) in ONE flat 64-byte
// aligned parameter buffer, a gradient buffer of the same layout, the largest
// batch, the batch of the last forward, and a workspace of named buffers sized
// at construction. Each network adds its tensors in checkpoint order and
// lists its workspace buffers once (allocate_workspace), so no buffer has to
// line up with an index by position.
#pragma once
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

#include "rl/aligned_allocator.h"
#include "rl/network.h"
#include "sim/world/random.h"

namespace skyisle::rl {

class FlatParamsNetwork : public Network {
 public:
  int max_batch() const override { return max_batch_; }
  size_t workspace_floats() const override { return workspace_floats_; }
  const std::vector<MlpTensor>& tensors() const override { return tensors_; }
  float* params() override { return params_.data(); }
  const float* params() const override { return params_.data(); }
  float* grads() override { return grads_.data(); }
  const float* grads() const override { return grads_.data(); }
  // Tensor by tensor in order: Glorot uniform weights U(-a, a), a = sqrt(6 / (in +
  // out)), and zero biases (the public MADDPG code's initialiser, rl/mlp.h).
  void init(sim::Rng& rng) override;

  // Layer k's weight and bias (tensors 2k and 2k+1, add_linear order) in params()
  // and in grads().
  const float* weight(int k) const { return params_.data() + tensors_[size_t(2 * k)].offset; }
  const float* bias(int k) const { return params_.data() + tensors_[size_t(2 * k + 1)].offset; }
  float* weight_grad(int k) { return grads_.data() + tensors_[size_t(2 * k)].offset; }
  float* bias_grad(int k) { return grads_.data() + tensors_[size_t(2 * k + 1)].offset; }

 protected:
  FlatParamsNetwork() = default;
  explicit FlatParamsNetwork(int max_batch) : max_batch_(max_batch) {}

  // Appends Linear layer `name`: "{name}.weight" [out][in], then "{name}.bias" [out].
  void add_linear(const std::string& name, int out, int in);
  // Zero-filled params and grads for the tensors added so far.
  void allocate_params();

  // One workspace buffer: its floats at max_batch, and whether only the backward
  // pass uses it (a forward-only network, a target, leaves those empty).
  struct WorkspaceBuffer {
    AlignedFloats* buffer;
    size_t floats;
    bool backward_only;
  };
  // Zero-fills every buffer at its size; workspace_floats() is then their total.
  void allocate_workspace(std::initializer_list<WorkspaceBuffer> buffers, bool forward_only);

  int max_batch_ = 0;
  int last_batch_ = -1;          // batch of the last forward (backward must match it)
  size_t workspace_floats_ = 0;  // a network with its own workspace layout sets it
  std::vector<MlpTensor> tensors_;
  AlignedFloats params_, grads_;
};

}  // namespace skyisle::rl
