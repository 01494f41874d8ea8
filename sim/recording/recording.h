// sim/recording/recording.h — the `.skyrep` episode recording (what `skyisle replay` and
// skyisle.Replay read). Binary, little-endian, every field serialised explicitly
// (sim/io/binary_io.h; never a struct memcpy).
//   0  8  magic "SKYREP\0\1"
//   8  4  u32 format version (1)
//  12  4  u32 header length H
//  16  H  header JSON: {"format":"skyisle.replay","format_version","skyisle_version",
//         "seed","red_policy","blue_policy","team_size":[N,M],"scenario":"<canonical
//         scenario JSON, as a string>"}. No creation time: the same scenario, seed and
//         actions give a byte-identical file.
//  then records: u8 tag, u32 payload length, payload.
//   'F' frame, one per step, streamed as the battle runs (frame 0 = just after reset):
//       i32 step; u16 U (= N+M) x uav; for red then blue: u16 count x track;
//       u16 A x action -- the actions that PRODUCED this frame (A = 0 in frame 0,
//       U after), moved to the previous RecordingFrame on read; u16 R (0 or U) x
//       f32 reward; u32 E x event; the capture state.
//       A uav, track, action, event and the capture state are the rows of
//       recording_uav_fields(), recording_track_fields(), recording_action_fields(),
//       recording_event_fields() and recording_capture_fields() in
//       sim/recording/recording_fields.cpp, in row order: that table is the layout
//       (version 1: 41, 24, 14, 10 and 7 bytes).
//   'E' trailer, last: u32 length + metrics JSON {"red":{EpisodeMetrics},"blue":{..},
//       "winner"}, u8 terminated, u8 truncated, u32 frame count, u32 CRC-32 (IEEE)
//       of every byte of the file before it.
// The writer streams to PATH.tmp and renames on finish, so PATH exists only complete.
// A truncated or corrupted file gives a RecordingError naming the file and offset;
// every length and count is checked against the bytes present before allocating.
#pragma once
#include <cstdint>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/world/action.h"
#include "sim/world/arena.h"
#include "sim/world/metrics.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecordingHeader {
  uint32_t format_version = 1;
  std::string skyisle_version;
  Scenario scenario;
  std::string scenario_json;     // canonical JSON as embedded
  uint64_t seed = 0;             // Arena::reset seed of this episode
  std::string red_policy, blue_policy;
  int team_size[2] = {0, 0};
};

struct RecordingFrame {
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

struct Recording {
  RecordingHeader header;
  std::vector<RecordingFrame> frames;
  EpisodeMetrics metrics[2];
  bool terminated = false, truncated = false;
};

// Streams an episode to disk: open at reset, add_step after each Arena::step,
// finish at the end. Writes to PATH.tmp and renames on finish, so a crash never
// leaves a half-written PATH.
class RecordingWriter {
 public:
  RecordingWriter() = default;
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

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
  uint32_t frames_ = 0;           // frame records written so far
  void put(const void* data, size_t n);
  void write_frame(const Arena& arena, std::span<const UavAction> actions);
};

Recording read_recording(const std::string& path);   // throws RecordingError
// The same on bytes in memory; `source` names them in messages.
Recording parse_recording(std::span<const unsigned char> bytes, const std::string& source);

// Re-simulates from the header's seed and the recorded actions; returns an empty
// string when every frame's state matches bit for bit, else the first mismatch.
std::string verify_recording(const Recording& r);

std::string recording_to_json(const Recording& r);
std::string recording_to_csv(const Recording& r);    // one row per uav per frame

}  // namespace skyisle::sim
