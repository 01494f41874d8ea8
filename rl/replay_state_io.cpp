// rl/replay_state_io.cpp — see replay_state_io.h.
#include "rl/replay_state_io.h"

#include <stdexcept>
#include <vector>

namespace skyisle::rl {
namespace {

template <typename T, typename Alloc>
size_t bytes_of(const std::vector<T, Alloc>& v, size_t rows, size_t capacity) {
  return capacity ? v.size() / capacity * rows * sizeof(T) : 0;
}

}  // namespace

size_t ReplayStateIO::state_bytes(const PrioritizedReplay& r) {
  const size_t n = r.size_, C = r.cfg_.capacity;
  return bytes_of(r.obs_, n, C) + bytes_of(r.act_half_, n, C) + bytes_of(r.act_idx_, n, C) +
         bytes_of(r.rew_, n, C) + n * (4 + 1 + 2 + 8 + 8);
}

void ReplayStateIO::save(const PrioritizedReplay& r, const std::string& p, SafetensorsWriter& w) {
  const size_t n = r.size_, C = r.cfg_.capacity;
  auto rows = [&](const auto& v) { return int64_t(C ? v.size() / C : 0); };
  // obs and act_half hold IEEE float16 (rl/float16.h): tagged F16 so other
  // safetensors readers decode them as numbers (files before this read as U16).
  // The buffer's arrays are views (SafetensorsWriter::add_view): the checkpoint
  // streams them from the buffer instead of holding a copy of it.
  w.add_view(p + ".obs", DType::F16, {int64_t(n), rows(r.obs_)}, r.obs_.data(), n * size_t(rows(r.obs_)) * 2);
  w.add_view(p + ".act_half", DType::F16, {int64_t(n), rows(r.act_half_)}, r.act_half_.data(),
             n * size_t(rows(r.act_half_)) * 2);
  w.add_view(p + ".act_idx", DType::U8, {int64_t(n), rows(r.act_idx_)}, r.act_idx_.data(),
             n * size_t(rows(r.act_idx_)));
  w.add_view(p + ".rew", DType::F32, {int64_t(n), rows(r.rew_)}, r.rew_.data(), n * size_t(rows(r.rew_)) * 4);
  w.add_view(p + ".next", DType::U32, {int64_t(n)}, r.next_.data(), n * 4);
  w.add_view(p + ".flags", DType::U8, {int64_t(n)}, r.flags_.data(), n);
  w.add_view(p + ".stream", DType::U16, {int64_t(n)}, r.stream_.data(), n * 2);
  w.add_view(p + ".seq", DType::U64, {int64_t(n)}, r.seq_.data(), n * 8);
  std::vector<double> leaves(n);
  for (size_t i = 0; i < n; ++i) leaves[i] = r.tree_.get(i);
  w.add_f64(p + ".leaves", {int64_t(n)}, leaves.data());
  // Scalars: write_, size_, seq_counter_, steps_added_ (u64) and max_priority_ (f64).
  uint64_t sc[4] = {r.write_, r.size_, r.seq_counter_, r.steps_added_};
  w.add_u64(p + ".counters", {4}, sc);
  w.add_f64(p + ".max_priority", {1}, &r.max_priority_);
  // Streams: last, head, count, last_seq, then the pending ring (slot, seq).
  const size_t S = r.streams_.size(), P = r.streams_.empty() ? 0 : r.streams_[0].pending.size();
  std::vector<uint64_t> st;
  st.reserve(S * (4 + 2 * P));
  for (const auto& s : r.streams_) {
    st.push_back(s.last);
    st.push_back(uint64_t(s.head));
    st.push_back(uint64_t(s.count));
    st.push_back(s.last_seq);
    for (size_t k = 0; k < P; ++k) st.push_back(s.pending[k]);
    for (size_t k = 0; k < P; ++k) st.push_back(s.pending_seq[k]);
  }
  w.add_u64(p + ".streams", {int64_t(S), int64_t(4 + 2 * P)}, st.data());
}

void ReplayStateIO::load(PrioritizedReplay& r, const std::string& p, const SafetensorsFile& f) {
  const size_t C = r.cfg_.capacity;
  const TensorInfo& oi = f.info(p + ".next");
  if (oi.shape.size() != 1 || oi.shape[0] < 0 || size_t(oi.shape[0]) > C)
    throw SafetensorsError(f.source() + ": tensor '" + p + ".next': " + std::to_string(oi.shape.empty() ? -1 : oi.shape[0]) +
                           " slots do not fit the replay capacity " + std::to_string(C));
  const size_t n = size_t(oi.shape[0]);
  auto rows = [&](const auto& v) { return int64_t(C ? v.size() / C : 0); };
  r.clear();
  // float16 tensors: F16, or U16 as older checkpoints tagged them (same bits).
  auto half = [&](const std::string& name) {
    return f.contains(name) && f.info(name).dtype == DType::U16 ? DType::U16 : DType::F16;
  };
  f.read_into(p + ".obs", half(p + ".obs"), {int64_t(n), rows(r.obs_)}, r.obs_.data(), n * size_t(rows(r.obs_)) * 2);
  f.read_into(p + ".act_half", half(p + ".act_half"), {int64_t(n), rows(r.act_half_)}, r.act_half_.data(),
              n * size_t(rows(r.act_half_)) * 2);
  f.read_into(p + ".act_idx", DType::U8, {int64_t(n), rows(r.act_idx_)}, r.act_idx_.data(),
              n * size_t(rows(r.act_idx_)));
  f.read_into(p + ".rew", DType::F32, {int64_t(n), rows(r.rew_)}, r.rew_.data(), n * size_t(rows(r.rew_)) * 4);
  f.read_into(p + ".next", DType::U32, {int64_t(n)}, r.next_.data(), n * 4);
  f.read_into(p + ".flags", DType::U8, {int64_t(n)}, r.flags_.data(), n);
  f.read_into(p + ".stream", DType::U16, {int64_t(n)}, r.stream_.data(), n * 2);
  f.read_into(p + ".seq", DType::U64, {int64_t(n)}, r.seq_.data(), n * 8);
  std::vector<double> leaves(n);
  f.read_f64(p + ".leaves", {int64_t(n)}, leaves.data());
  for (size_t i = 0; i < n; ++i)
    if (leaves[i] > 0.0) r.tree_.set(i, leaves[i]);
  uint64_t sc[4];
  f.read_u64(p + ".counters", {4}, sc);
  if (sc[0] >= C || sc[1] != n)
    throw SafetensorsError(f.source() + ": tensor '" + p + ".counters': inconsistent with the stored slots");
  r.write_ = uint32_t(sc[0]);
  r.size_ = size_t(sc[1]);
  r.seq_counter_ = sc[2];
  r.steps_added_ = sc[3];
  f.read_f64(p + ".max_priority", {1}, &r.max_priority_);
  const size_t S = r.streams_.size(), P = r.streams_.empty() ? 0 : r.streams_[0].pending.size();
  std::vector<uint64_t> st(S * (4 + 2 * P));
  f.read_u64(p + ".streams", {int64_t(S), int64_t(4 + 2 * P)}, st.data());
  size_t k = 0;
  for (auto& s : r.streams_) {
    s.last = uint32_t(st[k++]);
    s.head = int(st[k++]);
    s.count = int(st[k++]);
    s.last_seq = st[k++];
    for (size_t j = 0; j < P; ++j) s.pending[j] = uint32_t(st[k++]);
    for (size_t j = 0; j < P; ++j) s.pending_seq[j] = st[k++];
  }
}

}  // namespace skyisle::rl
