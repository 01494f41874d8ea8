// rl/network.h — what the MADDPG update needs of a network, so an actor or a
// critic can be the paper's per-agent MLP (rl/mlp.h) or an entity network that
// encodes each ally and enemy slot with a shared encoder (rl/entity_net.h).
//
// Every network keeps ONE flat parameter buffer and a gradient buffer of the same
// layout, described by tensors() (checkpoint names and shapes, PyTorch order);
// Adam, clipping, target copies and Polyak updates work on those buffers only.
// Activations are row-major [B][features]; the workspace is sized at
// construction for max_batch() rows and nothing allocates afterwards.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/world/random.h"

namespace skyisle::rl {

// Which networks MADDPG builds (TrainConfig key `arch`).
enum class Architecture : uint8_t {
  Paper,   // per-agent MLPs over the flat observation (paper 4.2); sizes grow with N
  Entity,  // rl/entity_net.h, one set per unit type; sizes independent of N
};

// One tensor of the flat buffer (for checkpoints and per-tensor clipping).
struct MlpTensor {
  std::string name;           // "layer0.weight", "enemy.bias", ...
  size_t offset = 0;          // in floats from params()
  std::vector<int> shape;     // {out, in} for weights, {out} for biases
  size_t size = 0;
};

class Network {
 public:
  virtual ~Network() = default;

  virtual int in() const = 0;    // floats of one input row
  virtual int out() const = 0;   // floats of one output row
  virtual int max_batch() const = 0;
  // Floats of the forward/backward workspace (activations and backward buffers).
  virtual size_t workspace_floats() const = 0;
  virtual const std::vector<MlpTensor>& tensors() const = 0;
  virtual float* params() = 0;
  virtual const float* params() const = 0;
  virtual float* grads() = 0;
  virtual const float* grads() const = 0;
  size_t num_params() const;     // sum of tensors()' sizes

  // Glorot uniform weights, zero biases (the public MADDPG code's initialiser).
  virtual void init(sim::Rng& rng) = 0;
  void zero_grad();

  // x: [batch][in]. forward copies x when the network needs it for backward;
  // forward_in_place reads x where it is, so x must stay unchanged until the
  // backward of this batch. Returns [batch][out], valid until the next forward.
  // batch outside [1, max_batch] throws std::invalid_argument.
  virtual const float* forward(const float* x, int batch) = 0;
  virtual const float* forward_in_place(const float* x, int batch) = 0;
  // dout = dLoss/dOutput [batch][out] of the LAST forward (same batch size).
  // Accumulates into grads() when accumulate_param_grads; returns dLoss/dInput
  // [batch][in] (or nullptr when !need_input_grad). A network that cannot give a
  // full input gradient throws std::logic_error when asked for one.
  virtual const float* backward(const float* dout, int batch, bool accumulate_param_grads = true,
                                bool need_input_grad = true) = 0;
  // dLoss/dInput restricted to columns [begin, begin+count) as [batch][count],
  // grads() untouched (the actor update's dQ/d(a_i)). Throws std::invalid_argument
  // for a range the network does not support.
  virtual const float* input_grad_range(const float* dout, int batch, int begin, int count) = 0;

  // Same tensors (names and shapes) or std::invalid_argument.
  void copy_params_from(const Network& src);
  // Polyak soft update (MADDPG target networks): this <- tau*src + (1-tau)*this.
  void soft_update_from(const Network& src, float tau);
  // Whether src has the same tensors (names and shapes) as this network.
  bool same_tensors(const Network& src) const;
};

}  // namespace skyisle::rl
