// rl/replay_state_io.h — the whole replay buffer in a checkpoint, so a resumed
// run continues bit for bit where it stopped. Tensors, in this order: the
// occupied slots of every column of the buffer's table (rl/prioritized_replay.cpp
// columns(): "{prefix}.obs", ".act_half", ".act_idx", ".rew", ".next", ".flags",
// ".stream", ".seq", each [n][width] or [n]), then ".leaves" (the sum tree is
// rebuilt from them: it is a pure function of its leaves, rl/sum_tree.cpp),
// ".counters", ".max_priority" and ".streams" (the per-stream n-step
// bookkeeping). The float16 columns are tagged F16; files that tagged them U16
// still load.
#pragma once
#include <cstddef>
#include <string>

#include "rl/prioritized_replay.h"
#include "rl/safetensors.h"

namespace skyisle::rl {

struct ReplayStateIO {
  // Bytes the state would take in a checkpoint (for the size policy).
  static size_t state_bytes(const PrioritizedReplay& r);
  // The same once the buffer is full (for the size printed when a run starts).
  static size_t full_state_bytes(const PrioritizedReplay& r);
  // Adds the buffer's arrays as views: `r` must not change until w.write() returns.
  static void save(const PrioritizedReplay& r, const std::string& prefix, SafetensorsWriter& w);
  // The buffer must have been constructed with the same ReplayConfig; throws
  // SafetensorsError (via the reader) or std::runtime_error naming the mismatch.
  static void load(PrioritizedReplay& r, const std::string& prefix, const SafetensorsFile& f);

 private:
  static size_t slot_bytes(const PrioritizedReplay& r);  // one slot's share of the state
};

}  // namespace skyisle::rl
