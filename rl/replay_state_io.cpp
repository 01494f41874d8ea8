// rl/replay_state_io.cpp — see replay_state_io.h.
#include "rl/replay_state_io.h"

#include <stdexcept>
#include <vector>

namespace skyisle::rl {
namespace {

// The tensor shape of n slots of a column: [n] (scalar) or [n][width].
std::vector<int64_t> column_shape(bool scalar, size_t n, size_t width) {
  if (scalar) return {int64_t(n)};
  return {int64_t(n), int64_t(width)};
}

}  // namespace

size_t ReplayStateIO::slot_bytes(const PrioritizedReplay& r) {
  size_t slot = sizeof(double);  // the sum tree's leaf ("{prefix}.leaves")
  for (const auto& c : PrioritizedReplay::columns()) slot += c.width(r.sizes_) * c.element_bytes();
  return slot;
}

size_t ReplayStateIO::state_bytes(const PrioritizedReplay& r) { return r.size_ * slot_bytes(r); }

size_t ReplayStateIO::full_state_bytes(const PrioritizedReplay& r) {
  return r.cfg_.capacity * slot_bytes(r);
}

void ReplayStateIO::save(const PrioritizedReplay& r, const std::string& p, SafetensorsWriter& w) {
  const size_t n = r.size_;
  // The columns are views (SafetensorsWriter::add_view): the checkpoint streams
  // them from the buffer instead of holding a copy of it. The float16 columns are
  // tagged F16 (rl/float16.h) so other safetensors readers decode them as numbers.
  for (const auto& c : PrioritizedReplay::columns()) {
    const size_t width = c.width(r.sizes_);
    PrioritizedReplay::visit_column(r, c, [&](const auto& v) {
      w.add_view(p + "." + c.name, c.dtype, column_shape(c.scalar, n, width), v.data(), n * width * c.element_bytes());
    });
  }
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
  // The slot count is the length of the first column.
  const auto& columns = PrioritizedReplay::columns();
  const std::string first = p + "." + columns.front().name;
  const TensorInfo& oi = f.info(first);
  if (oi.shape.size() != (columns.front().scalar ? 1u : 2u) || oi.shape[0] < 0 || size_t(oi.shape[0]) > C)
    throw SafetensorsError(f.source() + ": tensor '" + first + "': " + std::to_string(oi.shape.empty() ? -1 : oi.shape[0]) +
                           " slots do not fit the replay capacity " + std::to_string(C));
  const size_t n = size_t(oi.shape[0]);
  r.clear();
  for (const auto& c : columns) {
    const std::string name = p + "." + c.name;
    const size_t width = c.width(r.sizes_);
    // float16 columns: F16, or U16 as older checkpoints tagged them (same bits).
    const DType dtype = c.dtype == DType::F16 && f.contains(name) && f.info(name).dtype == DType::U16 ? DType::U16 : c.dtype;
    PrioritizedReplay::visit_column(r, c, [&](auto& v) {
      f.read_into(name, dtype, column_shape(c.scalar, n, width), v.data(), n * width * c.element_bytes());
    });
  }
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
