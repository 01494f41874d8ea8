// rl/replay_state_io.h — the whole replay buffer in a checkpoint, so a resumed
// run continues bit for bit where it stopped. Only the
// occupied part of each array is written (tensors "{prefix}.obs" ... plus the
// per-stream n-step bookkeeping), and the sum tree is rebuilt from its leaves
// (the tree is a pure function of its leaves, rl/sum_tree.cpp). The float16
// arrays (observations, continuous actions) are tagged F16; files that tagged
// them U16 still load.
#pragma once
#include <cstddef>
#include <string>

#include "rl/prioritized_replay.h"
#include "rl/safetensors.h"

namespace skyisle::rl {

struct ReplayStateIO {
  // Bytes the state would take in a checkpoint (for the size policy).
  static size_t state_bytes(const PrioritizedReplay& r);
  // Adds the buffer's arrays as views: `r` must not change until w.write() returns.
  static void save(const PrioritizedReplay& r, const std::string& prefix, SafetensorsWriter& w);
  // The buffer must have been constructed with the same ReplayConfig; throws
  // SafetensorsError (via the reader) or std::runtime_error naming the mismatch.
  static void load(PrioritizedReplay& r, const std::string& prefix, const SafetensorsFile& f);
};

}  // namespace skyisle::rl
