// rl/flat_params_network.cpp — see flat_params_network.h.
#include "rl/flat_params_network.h"

#include <algorithm>
#include <cmath>

namespace skyisle::rl {

void FlatParamsNetwork::init(sim::Rng& rng) {
  for (const MlpTensor& t : tensors_) {
    float* w = params_.data() + t.offset;
    if (t.shape.size() == 2) {
      // Glorot & Bengio 2010 uniform limit; TF fully_connected's default initializer.
      const float a = std::sqrt(6.0f / float(t.shape[0] + t.shape[1]));
      for (size_t i = 0; i < t.size; ++i) w[i] = rng.uniform(-a, a);
    } else {
      std::fill_n(w, t.size, 0.0f);
    }
  }
}

void FlatParamsNetwork::add_linear(const std::string& name, int out, int in) {
  size_t off = tensors_.empty() ? 0 : tensors_.back().offset + tensors_.back().size;
  tensors_.push_back({name + ".weight", off, {out, in}, size_t(out) * size_t(in)});
  off += size_t(out) * size_t(in);
  tensors_.push_back({name + ".bias", off, {out}, size_t(out)});
}

void FlatParamsNetwork::allocate_params() {
  const size_t n = num_params();
  params_.assign(n, 0.0f);
  grads_.assign(n, 0.0f);
}

void FlatParamsNetwork::allocate_workspace(std::initializer_list<WorkspaceBuffer> buffers, bool forward_only) {
  workspace_floats_ = 0;
  for (const WorkspaceBuffer& b : buffers) {
    b.buffer->assign(forward_only && b.backward_only ? 0 : b.floats, 0.0f);
    workspace_floats_ += b.buffer->size();
  }
}

}  // namespace skyisle::rl
