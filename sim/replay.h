// sim/replay.h — the `.skyrep` episode recording (SPEC 5). Binary, little-endian:
//   magic "SKYREP\0\1", u32 format version, u32 header length, header JSON
//   (scenario embedded canonically, seed, policies, skyisle version, team sizes),
//   then one frame record per step (tag 'F'), streamed as the battle runs, then
//   a trailer record (tag 'E') with final metrics JSON and a CRC-32 over every
//   preceding byte. Frame: step, per-uav state (UavState fields), the actions
//   that produced the next state, rewards, events, capture state.
// A truncated or corrupted file gives a ReplayError naming the file and offset.
#pragma once
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/action.h"
#include "sim/arena.h"
#include "sim/metrics.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace skyisle::sim {

class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReplayHeader {
  uint32_t format_version = 1;
  std::string skyisle_version;
  Scenario scenario;
  std::string scenario_json;     // canonical JSON as embedded
  uint64_t seed = 0;             // Arena::reset seed of this episode
  std::string red_policy, blue_policy;
  int team_size[2] = {0, 0};
};

struct ReplayFrame {
  int step = 0;                   // state after `step` steps (0 = initial)
  std::vector<UavState> uavs;
  std::vector<Track> tracks[2];
  std::vector<UavAction> actions; // actions applied to go from this frame to the next (empty on the last)
  std::vector<float> rewards;     // rewards received arriving at this frame
  std::vector<Event> events;      // events of the step that produced this frame
  int capture_holder = -1;
  float capture_progress = 0;
  bool contested = false;
  int captured_by = -1;
};

struct Replay {
  ReplayHeader header;
  std::vector<ReplayFrame> frames;
  EpisodeMetrics metrics[2];
  bool terminated = false, truncated = false;
};

// Streams an episode to disk: open at reset, add_step after each Arena::step,
// finish at the end. Writes to PATH.tmp and renames on finish, so a crash never
// leaves a half-written PATH.
class ReplayWriter {
 public:
  ReplayWriter() = default;
  ~ReplayWriter();
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;

  // Writes the header and frame 0 (the arena's state just after reset).
  void open(const std::string& path, const Arena& arena, const std::string& red_policy,
            const std::string& blue_policy);
  // Records the actions just applied and the resulting state.
  void add_step(const Arena& arena, std::span<const UavAction> actions);
  void finish(const Arena& arena);
  bool is_open() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_, tmp_path_;
  uint32_t crc_ = 0;
  std::vector<unsigned char> buf_;
  void put(const void* data, size_t n);
};

Replay read_replay(const std::string& path);   // throws ReplayError

// Re-simulates from the header's seed and the recorded actions; returns an empty
// string when every frame's state matches bit for bit, else the first mismatch.
std::string verify_replay(const Replay& r);

std::string replay_to_json(const Replay& r);
std::string replay_to_csv(const Replay& r);    // one row per uav per frame

}  // namespace skyisle::sim
