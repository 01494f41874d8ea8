// rl/network.cpp — the parts of rl/network.h that work on the flat buffers only.
#include "rl/network.h"

#include <Eigen/Core>
#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace skyisle::rl {

size_t Network::num_params() const {
  size_t n = 0;
  for (const MlpTensor& t : tensors()) n += t.size;
  return n;
}

void Network::zero_grad() { std::fill_n(grads(), num_params(), 0.0f); }

bool Network::same_tensors(const Network& src) const {
  const auto& a = tensors();
  const auto& b = src.tensors();
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k)
    if (a[k].name != b[k].name || a[k].shape != b[k].shape || a[k].offset != b[k].offset) return false;
  return true;
}

void Network::copy_params_from(const Network& src) {
  if (!same_tensors(src)) throw std::invalid_argument("Network::copy_params_from: shape mismatch");
  std::memcpy(params(), src.params(), sizeof(float) * num_params());
}

void Network::soft_update_from(const Network& src, float tau) {
  if (!same_tensors(src)) throw std::invalid_argument("Network::soft_update_from: shape mismatch");
  const Eigen::Index n = Eigen::Index(num_params());
  Eigen::Map<Eigen::VectorXf> t(params(), n);
  Eigen::Map<const Eigen::VectorXf> s(src.params(), n);
  t = tau * s + (1.0f - tau) * t;
}

}  // namespace skyisle::rl
