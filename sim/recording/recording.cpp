// sim/recording/recording.cpp — the `.skyrep` recorder, reader, verifier and exporters.
// The byte layout is documented at the top of sim/recording/recording.h (the per-item fields
// are the table of sim/recording/recording_fields.h); this file is the one
// place that writes or reads it. Reading is two passes: first the framing (record
// tags and lengths, checked against the file size before anything is allocated)
// and the trailer's CRC-32, then the contents. So a truncated file is reported as
// truncated, a complete but altered one as a checksum mismatch, and no length or
// count field can make the reader allocate more than the file it was given.
#include "sim/recording/recording.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <optional>
#include <system_error>

#include "sim/io/binary_io.h"
#include "sim/io/crc32.h"
#include "sim/io/json_depth.h"
#include "sim/recording/recording_fields.h"

namespace skyisle::sim {
namespace {

constexpr unsigned char kMagic[8] = {'S', 'K', 'Y', 'R', 'E', 'P', 0, 1};
constexpr uint32_t kFormatVersion = 1;
constexpr size_t kFileHeaderBytes = 16;  // magic + version + header length
constexpr uint8_t kTagFrame = 'F';
constexpr uint8_t kTagEnd = 'E';
constexpr size_t kRecordHeaderBytes = 5;  // tag + u32 payload length
// Trailer payload without its metrics JSON: u32 json length, u8 terminated,
// u8 truncated, u32 frame count, u32 crc.
constexpr size_t kTrailerFixedBytes = 4 + 1 + 1 + 4 + 4;
// Frames are flushed to the .tmp in batches so a killed process leaves a
// readable (truncated) prefix without paying a syscall per step.
constexpr uint32_t kFlushEveryFrames = 64;
constexpr int kMaxTeamSize = 4096;  // far beyond the 50 v 50 target; bounds allocations

constexpr uint8_t kMaxEventType = uint8_t(EventType::Captured);

// Shortest text that reads back to the same float (C++17 to_chars), so exports
// are exact and readable ("0.3", not "0.30000001192092896").
std::string fmt_float(float v) {
  char b[32];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}
std::string fmt_double(double v) {
  char b[32];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}
// A float as the JSON number with the same shortest text.
double json_float(float v) {
  if (!std::isfinite(v)) return double(v);  // nlohmann writes null for these
  std::string s = fmt_float(v);
  double d = 0;
  std::from_chars(s.data(), s.data() + s.size(), d);
  return d;
}
std::string hex32(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

// ---- the pieces of a frame, walked along their rows (sim/recording/recording_fields.h) ----

void write_wire(ByteWriter& w, Wire type, WireValue v) {
  switch (type) {
    case Wire::U8: w.u8(uint8_t(v.i)); return;
    case Wire::I8: w.i8(int8_t(v.i)); return;
    case Wire::I16: w.i16(int16_t(v.i)); return;
    case Wire::F32: w.f32(v.f); return;
  }
}

WireValue read_wire(ByteReader& r, Wire type) {
  WireValue v;
  switch (type) {
    case Wire::U8: v.i = r.u8(); break;
    case Wire::I8: v.i = r.i8(); break;
    case Wire::I16: v.i = r.i16(); break;
    case Wire::F32: v.f = r.f32(); break;
  }
  return v;
}

template <class S>
void write_item(ByteWriter& w, std::span<const RecordingField<S>> rows, const S& item) {
  for (const RecordingField<S>& f : rows) write_wire(w, f.wire, f.access.get(item));
}

// Whether the reader accepts `v` in a field checked by `c`; `slot_team` is the
// team owning the item's slot (UAVs only).
bool accepted(Check c, int64_t v, int slot_team) {
  switch (c) {
    case Check::None: return true;
    case Check::Flag:
    case Check::UavType:
    case Check::Team: return v <= 1;
    case Check::SlotTeam: return v == slot_team;
    case Check::EventType: return v <= kMaxEventType;
  }
  return false;
}

template <class S>
std::string refusal(const RecordingField<S>& f, int64_t v, int slot_team) {
  const std::string name = f.name, x = std::to_string(v);
  switch (f.check) {
    case Check::Flag: return name + " flag " + x;
    case Check::UavType: return name + " " + x + " is not 0 or 1";
    case Check::SlotTeam: return name + " " + x + " in a " + team_name(slot_team) + " slot";
    case Check::EventType: return name + " " + x + " is unknown";
    case Check::None:
    case Check::Team: break;
  }
  return name + " " + x;
}

// Reads one item into `item`; returns what is wrong with its first refused
// field, or "" when every field is accepted.
template <class S>
std::string read_item(ByteReader& r, std::span<const RecordingField<S>> rows, S& item, int slot_team = -1) {
  for (const RecordingField<S>& f : rows) {
    const WireValue v = read_wire(r, f.wire);
    if (!accepted(f.check, v.i, slot_team)) return refusal(f, v.i, slot_team);
    f.access.set(item, v);
  }
  return {};
}

nlohmann::ordered_json metrics_to_json(const EpisodeMetrics& m) {
  nlohmann::ordered_json j;
  for_each_metric(m, [&](const char* key, const auto& v) { j[key] = v; });
  return j;
}

// ---- reading -----------------------------------------------------------------

struct Source {
  const std::string& name;
  [[noreturn]] void fail(const std::string& msg) const { throw RecordingError(name + ": " + msg); }
  [[noreturn]] void truncated(size_t at, size_t frame, const std::string& what) const {
    fail("truncated at byte " + std::to_string(at) + " (frame " + std::to_string(frame) +
         " of ?): " + what);
  }
  [[noreturn]] void corrupt(size_t at, const std::string& what) const {
    fail("corrupted at byte " + std::to_string(at) + ": " + what);
  }
};

const nlohmann::json& field(const Source& src, const nlohmann::json& obj, const char* obj_name,
                            const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) src.fail(std::string(obj_name) + "." + key + ": missing");
  return *it;
}
int64_t int_field(const Source& src, const nlohmann::json& obj, const char* obj_name,
                  const char* key, int64_t lo, int64_t hi) {
  const auto& v = field(src, obj, obj_name, key);
  if (!v.is_number_integer())
    src.fail(std::string(obj_name) + "." + key + ": expected an integer, got " + v.dump());
  // Unsigned values above int64 range are out of every range we accept.
  if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX))
    src.fail(std::string(obj_name) + "." + key + ": out of range");
  int64_t x = v.get<int64_t>();
  if (x < lo || x > hi)
    src.fail(std::string(obj_name) + "." + key + ": " + std::to_string(x) + " is outside [" +
             std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}
double num_field(const Source& src, const nlohmann::json& obj, const char* obj_name,
                 const char* key) {
  const auto& v = field(src, obj, obj_name, key);
  if (!v.is_number()) src.fail(std::string(obj_name) + "." + key + ": expected a number");
  return v.get<double>();
}
std::string str_field(const Source& src, const nlohmann::json& obj, const char* obj_name,
                      const char* key) {
  const auto& v = field(src, obj, obj_name, key);
  if (!v.is_string()) src.fail(std::string(obj_name) + "." + key + ": expected a string");
  return v.get<std::string>();
}

EpisodeMetrics metrics_from_json(const Source& src, const nlohmann::json& j, const char* name) {
  if (!j.is_object()) src.fail(std::string(name) + ": expected an object");
  EpisodeMetrics m;
  m.average_reward = num_field(src, j, name, "average_reward");
  m.preservation = num_field(src, j, name, "preservation");
  const std::string o = str_field(src, j, name, "outcome");
  if (o == "win") m.outcome = Outcome::Win;
  else if (o == "loss") m.outcome = Outcome::Loss;
  else if (o == "draw") m.outcome = Outcome::Draw;
  else src.fail(std::string(name) + ".outcome: unknown value \"" + o + "\"");
  const auto& cap = field(src, j, name, "captured");
  if (!cap.is_boolean()) src.fail(std::string(name) + ".captured: expected true or false");
  m.captured = cap.get<bool>();
  constexpr int64_t big = INT32_MAX;
  m.kills = int(int_field(src, j, name, "kills", 0, big));
  m.losses = int(int_field(src, j, name, "losses", 0, big));
  m.shots = int(int_field(src, j, name, "shots", 0, big));
  m.hits = int(int_field(src, j, name, "hits", 0, big));
  m.failed_attacks = int(int_field(src, j, name, "failed_attacks", 0, big));
  m.detections = int(int_field(src, j, name, "detections", 0, big));
  m.length = int(int_field(src, j, name, "length", 0, big));
  const std::string r = str_field(src, j, name, "end_reason");
  if (r == "none") m.end_reason = EndReason::None;
  else if (r == "elimination") m.end_reason = EndReason::Elimination;
  else if (r == "capture") m.end_reason = EndReason::Capture;
  else if (r == "time_limit") m.end_reason = EndReason::TimeLimit;
  else src.fail(std::string(name) + ".end_reason: unknown value \"" + r + "\"");
  return m;
}

// The header holds the canonical scenario (about 6 levels deep); the
// trailer's metrics 3. Deeper text is refused before parsing (sim/io/json_depth.h).
constexpr int kMaxHeaderDepth = 40, kMaxTrailerDepth = 8;

// Parses the JSON text `what` ("header JSON") of the file, at most `max_depth` deep.
nlohmann::json parse_json_text(const Source& src, std::string_view text, int max_depth, const char* what) {
  if (json_depth(text) > max_depth)
    src.fail(std::string(what) + " is nested deeper than " + std::to_string(max_depth) + " levels");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    src.fail(std::string(what) + " does not parse: " + e.what());
  }
}

RecordingHeader decode_header(const Source& src, std::string_view text) {
  const nlohmann::json j = parse_json_text(src, text, kMaxHeaderDepth, "header JSON");
  if (!j.is_object()) src.fail("header: expected a JSON object");
  RecordingHeader h;
  if (str_field(src, j, "header", "format") != "skyisle.replay")
    src.fail("header.format: expected \"skyisle.replay\"");
  h.format_version = uint32_t(int_field(src, j, "header", "format_version", 0, UINT32_MAX));
  if (h.format_version != kFormatVersion)
    src.fail("header.format_version " + std::to_string(h.format_version) +
             " disagrees with the file's format version " + std::to_string(kFormatVersion));
  h.skyisle_version = str_field(src, j, "header", "skyisle_version");
  const auto& seed = field(src, j, "header", "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<int64_t>() >= 0))
    src.fail("header.seed: expected an unsigned integer");
  h.seed = seed.get<uint64_t>();
  h.red_policy = str_field(src, j, "header", "red_policy");
  h.blue_policy = str_field(src, j, "header", "blue_policy");
  const auto& ts = field(src, j, "header", "team_size");
  if (!ts.is_array() || ts.size() != 2)
    src.fail("header.team_size: expected an array of two integers");
  for (int t = 0; t < 2; ++t) {
    if (!ts[size_t(t)].is_number_integer()) src.fail("header.team_size: expected integers");
    int64_t n = ts[size_t(t)].get<int64_t>();
    if (n < 1 || n > kMaxTeamSize)
      src.fail("header.team_size[" + std::to_string(t) + "]: " + std::to_string(n) +
               " is outside [1, " + std::to_string(kMaxTeamSize) + "]");
    h.team_size[t] = int(n);
  }
  h.scenario_json = str_field(src, j, "header", "scenario");
  ScenarioLoad load = parse_scenario(h.scenario_json, src.name + " (embedded scenario)");
  if (!load.scenario) {
    std::string msg = "header.scenario: the embedded scenario is invalid: ";
    if (!load.problems.empty()) msg += load.problems[0].path + ": " + load.problems[0].message;
    if (load.problems.size() > 1) msg += " (+" + std::to_string(load.problems.size() - 1) + " more)";
    src.fail(msg);
  }
  h.scenario = std::move(*load.scenario);
  for (int t = 0; t < 2; ++t)
    if (h.scenario.team(t).size != h.team_size[t])
      src.fail("header.team_size[" + std::to_string(t) + "]: " + std::to_string(h.team_size[t]) +
               " disagrees with the embedded scenario's " + team_name(t) + ".size " +
               std::to_string(h.scenario.team(t).size));
  return h;
}

// Decodes one frame record's payload. `index` is the frame's position in the file.
// Actions in the file are the ones that produced this frame; they are returned in
// `produced_by` and moved to the previous frame by the caller.
void decode_frame(const Source& src, ByteReader& r, size_t index, const RecordingHeader& h,
                  RecordingFrame& f, std::vector<UavAction>& produced_by) {
  const size_t record_start = r.pos();
  auto bad = [&](const std::string& what) {
    src.corrupt(record_start, "frame " + std::to_string(index) + ": " + what);
  };
  const int n_total = h.team_size[0] + h.team_size[1];
  f.step = r.i32();
  if (f.step != int(index))
    bad("step " + std::to_string(f.step) + " where " + std::to_string(index) + " was expected");
  const uint16_t n_uavs = r.u16();
  if (n_uavs != n_total)
    bad(std::to_string(n_uavs) + " UAVs where the header's teams have " + std::to_string(n_total));
  r.need(size_t(n_uavs) * item_bytes(recording_uav_fields()));
  f.uavs.resize(n_uavs);
  for (int i = 0; i < n_uavs; ++i) {
    const int slot_team = i < h.team_size[0] ? 0 : 1;
    if (std::string p = read_item(r, recording_uav_fields(), f.uavs[size_t(i)], slot_team); !p.empty())
      bad("uav " + std::to_string(i) + ": " + p);
  }
  for (int t = 0; t < 2; ++t) {
    const uint16_t n = r.u16();
    const int enemies = h.team_size[other_team(t)];
    if (n != enemies)
      bad(std::string(team_name(t)) + " picture holds " + std::to_string(n) +
          " tracks where the enemy has " + std::to_string(enemies) + " UAVs");
    r.need(size_t(n) * item_bytes(recording_track_fields()));
    f.tracks[t].resize(n);
    for (size_t e = 0; e < n; ++e)
      if (std::string p = read_item(r, recording_track_fields(), f.tracks[t][e]); !p.empty())
        bad(std::string(team_name(t)) + " track of enemy " + std::to_string(e) + ": " + p);
  }
  const uint16_t n_actions = r.u16();
  const int want_actions = index == 0 ? 0 : n_total;
  if (n_actions != want_actions)
    bad(std::to_string(n_actions) + " actions where " + std::to_string(want_actions) +
        " were expected");
  r.need(size_t(n_actions) * item_bytes(recording_action_fields()));
  produced_by.resize(n_actions);
  for (size_t i = 0; i < n_actions; ++i)
    if (std::string p = read_item(r, recording_action_fields(), produced_by[i]); !p.empty())
      bad("action " + std::to_string(i) + ": " + p);
  const uint16_t n_rewards = r.u16();
  if (n_rewards != 0 && n_rewards != n_total)
    bad(std::to_string(n_rewards) + " rewards where 0 or " + std::to_string(n_total) +
        " were expected");
  r.need(size_t(n_rewards) * 4);
  f.rewards.resize(n_rewards);
  for (float& x : f.rewards) x = r.f32();
  const uint32_t n_events = r.u32();
  // Checked against the bytes present before resize: a forged count cannot allocate.
  if (size_t(n_events) > r.remaining() / item_bytes(recording_event_fields()))
    bad(std::to_string(n_events) + " events do not fit in the record");
  f.events.resize(n_events);
  for (Event& e : f.events) {
    if (std::string p = read_item(r, recording_event_fields(), e); !p.empty()) bad("event " + p);
    if (e.unit < -1 || e.unit >= h.team_size[e.team] || e.target < -1 ||
        e.target >= h.team_size[other_team(e.team)])
      bad(std::string("event ") + event_name(e.type) + " names unit " + std::to_string(e.unit) +
          " / target " + std::to_string(e.target) + " outside the teams");
  }
  if (std::string p = read_item(r, recording_capture_fields<RecordingFrame>(), f); !p.empty())
    bad("capture " + p);
  if (f.capture_holder < -1 || f.capture_holder > 1 || f.captured_by < -1 || f.captured_by > 1)
    bad("capture holder/captured_by outside -1..1");
  if (!r.at_end()) bad(std::to_string(r.remaining()) + " unread bytes at the end of the record");
}

}  // namespace

// ---- RecordingWriter --------------------------------------------------------------

RecordingWriter::~RecordingWriter() {
  // Destroyed without finish() (an exception unwound the recording loop): the
  // partial .tmp is removed so no half-written file is left behind. A killed
  // process never runs this; its .tmp stays and reads as "truncated".
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

void RecordingWriter::put(const void* data, size_t n) {
  if (std::fwrite(data, 1, n, file_) != n)
    throw RecordingError(tmp_path_ + ": write failed: " + std::strerror(errno));
  crc_ = crc32_update(crc_, data, n);
}

void RecordingWriter::write_frame(const Arena& arena, std::span<const UavAction> actions) {
  const WorldState& s = arena.state();
  buf_.clear();
  ByteWriter w(buf_);
  w.u8(kTagFrame);
  w.u32(0);  // payload length, patched below
  w.i32(s.step);
  w.u16(uint16_t(s.uavs.size()));
  for (const UavState& u : s.uavs) write_item(w, recording_uav_fields(), u);
  for (int t = 0; t < 2; ++t) {
    w.u16(uint16_t(s.tracks[t].size()));
    for (const Track& k : s.tracks[t]) write_item(w, recording_track_fields(), k);
  }
  w.u16(uint16_t(actions.size()));
  for (const UavAction& a : actions) write_item(w, recording_action_fields(), a);
  // The arena may leave the reward vector empty before the first step.
  w.u16(uint16_t(s.reward.size()));
  for (float x : s.reward) w.f32(x);
  w.u32(uint32_t(s.events.size()));
  for (const Event& e : s.events) write_item(w, recording_event_fields(), e);
  write_item(w, recording_capture_fields<WorldState>(), s);
  w.patch_u32(1, uint32_t(buf_.size() - kRecordHeaderBytes));
  put(buf_.data(), buf_.size());
  ++frames_;
  if (frames_ % kFlushEveryFrames == 0) std::fflush(file_);
}

void RecordingWriter::open(const std::string& path, const Arena& arena,
                        const std::string& red_policy, const std::string& blue_policy) {
  if (file_) throw RecordingError(path + ": RecordingWriter::open while " + path_ + " is still open");
  const WorldState& s = arena.state();
  if (s.step != 0)
    throw RecordingError(path + ": RecordingWriter::open must follow Arena::reset (arena is at step " +
                      std::to_string(s.step) + ")");
  path_ = path;
  tmp_path_ = path + ".tmp";
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (!file_) throw RecordingError(tmp_path_ + ": cannot open for writing: " + std::strerror(errno));
  crc_ = 0;
  frames_ = 0;
  const size_t n = s.uavs.size();
  const size_t uav = item_bytes(recording_uav_fields()), track = item_bytes(recording_track_fields()),
               action = item_bytes(recording_action_fields()), event = item_bytes(recording_event_fields());
  const size_t frame_bytes = kRecordHeaderBytes + 4 + 2 + n * uav + 2 * (2 + n * track) + 2 + n * action +
                             2 + n * 4 + 4 + 16 * n * event + item_bytes(recording_capture_fields<WorldState>());
  // Reserved once; clear() keeps capacity, so add_step does not allocate unless a
  // step has more than 16 events per UAV.
  buf_.reserve(std::max<size_t>(frame_bytes, 1 << 16));

  nlohmann::ordered_json h;
  h["format"] = "skyisle.replay";
  h["format_version"] = kFormatVersion;
  h["skyisle_version"] = SKYISLE_VERSION;
  h["seed"] = arena.episode_seed();
  h["red_policy"] = red_policy;
  h["blue_policy"] = blue_policy;
  h["team_size"] = {arena.team_size(0), arena.team_size(1)};
  h["scenario"] = scenario_to_json(arena.scenario());
  const std::string text = h.dump();

  buf_.clear();
  ByteWriter w(buf_);
  w.bytes(kMagic, sizeof kMagic);
  w.u32(kFormatVersion);
  w.u32(uint32_t(text.size()));
  w.bytes(text.data(), text.size());
  put(buf_.data(), buf_.size());
  write_frame(arena, {});
}

void RecordingWriter::add_step(const Arena& arena, std::span<const UavAction> actions) {
  if (!file_) throw RecordingError("RecordingWriter::add_step without open()");
  if (arena.state().step != int(frames_))
    throw RecordingError(path_ + ": add_step must follow each Arena::step exactly once (arena at step " +
                      std::to_string(arena.state().step) + ", recording holds " +
                      std::to_string(frames_) + " frames)");
  if (actions.size() != size_t(arena.num_uavs()))
    throw RecordingError(path_ + ": add_step got " + std::to_string(actions.size()) +
                      " actions for " + std::to_string(arena.num_uavs()) + " UAVs");
  write_frame(arena, actions);
}

void RecordingWriter::finish(const Arena& arena) {
  if (!file_) throw RecordingError("RecordingWriter::finish without open()");
  nlohmann::ordered_json m;
  m["red"] = metrics_to_json(arena.metrics(0));
  m["blue"] = metrics_to_json(arena.metrics(1));
  m["winner"] = arena.state().winner;
  const std::string text = m.dump();
  buf_.clear();
  ByteWriter w(buf_);
  w.u8(kTagEnd);
  w.u32(uint32_t(kTrailerFixedBytes + text.size()));
  w.u32(uint32_t(text.size()));
  w.bytes(text.data(), text.size());
  w.u8(arena.state().terminated ? 1 : 0);
  w.u8(arena.state().truncated ? 1 : 0);
  w.u32(frames_);
  put(buf_.data(), buf_.size());
  // The CRC covers every byte before it, including this record's own start.
  buf_.clear();
  w.u32(crc_);
  put(buf_.data(), buf_.size());
  std::FILE* f = file_;
  file_ = nullptr;
  bool ok = std::fflush(f) == 0;
  int err = errno;
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    std::remove(tmp_path_.c_str());
    throw RecordingError(tmp_path_ + ": write failed: " + std::strerror(err));
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp_path_.c_str());
    throw RecordingError(path_ + ": cannot rename " + tmp_path_ + " into place: " + std::strerror(e));
  }
}

// ---- reading -------------------------------------------------------------------

Recording parse_recording(std::span<const unsigned char> bytes, const std::string& source) {
  const Source src{source};
  const unsigned char* d = bytes.data();
  const size_t size = bytes.size();

  // Magic first, on whatever prefix exists, so a foreign file is never called truncated.
  if (size == 0) src.fail("empty file, not a skyisle replay");
  if (std::memcmp(d, kMagic, std::min(size, sizeof kMagic)) != 0)
    src.fail("not a skyisle replay (bad magic)");
  if (size < kFileHeaderBytes) src.truncated(size, 0, "file ends inside the file header");
  ByteReader top(d, sizeof kMagic, size);
  const uint32_t version = top.u32();
  if (version != kFormatVersion)
    src.fail("unsupported format version " + std::to_string(version) + " (this build reads " +
             std::to_string(kFormatVersion) + ")");
  const uint32_t header_len = top.u32();
  if (header_len > top.remaining())
    src.truncated(size, 0, "file ends inside the header JSON (it declares " +
                               std::to_string(header_len) + " bytes, " +
                               std::to_string(top.remaining()) + " remain)");
  const std::string_view header_text = top.view(header_len);

  // Pass 1: framing. Record offsets only; nothing sized by a file field is allocated.
  std::vector<size_t> frame_at;  // payload offset of each frame record
  std::vector<uint32_t> frame_len;
  size_t trailer_at = 0;
  uint32_t trailer_len = 0;
  while (true) {
    const size_t at = top.pos();
    if (top.at_end())
      src.truncated(at, frame_at.size(),
                    "file ends after " + std::to_string(frame_at.size()) +
                        " frames without a trailer record (the recording was not finished)");
    if (top.remaining() < kRecordHeaderBytes)
      src.truncated(size, frame_at.size(), "file ends inside a record header");
    const uint8_t tag = top.u8();
    const uint32_t len = top.u32();
    if (tag != kTagFrame && tag != kTagEnd) {
      char t[8];
      std::snprintf(t, sizeof t, "0x%02x", tag);
      src.corrupt(at, std::string("unknown record tag ") + t + " (expected 'F' frame or 'E' trailer)");
    }
    if (len > top.remaining())
      src.truncated(size, frame_at.size(),
                    std::string("file ends inside a ") + (tag == kTagFrame ? "frame" : "trailer") +
                        " record (it declares " + std::to_string(len) + " bytes, " +
                        std::to_string(top.remaining()) + " remain)");
    if (tag == kTagFrame) {
      frame_at.push_back(top.pos());
      frame_len.push_back(len);
      top.skip(len);
      continue;
    }
    trailer_at = top.pos();
    trailer_len = len;
    top.skip(len);
    if (!top.at_end())
      src.corrupt(top.pos(), std::to_string(top.remaining()) + " bytes after the trailer record");
    break;
  }
  if (trailer_len < kTrailerFixedBytes)
    src.corrupt(trailer_at, "trailer record of " + std::to_string(trailer_len) +
                                " bytes is shorter than its fixed fields");
  const uint32_t computed = crc32(d, size - 4);
  ByteReader crc_reader(d, size - 4, size);
  const uint32_t stored = crc_reader.u32();
  if (stored != computed)
    src.fail("checksum mismatch (stored " + hex32(stored) + ", computed " + hex32(computed) + ")");
  if (frame_at.empty()) src.corrupt(kFileHeaderBytes + header_len, "no frame records");

  // Pass 2: contents. The checksum matched, so errors here mean a faulty writer.
  Recording rep;
  rep.header = decode_header(src, header_text);
  rep.frames.resize(frame_at.size());
  std::vector<UavAction> produced_by;
  for (size_t k = 0; k < frame_at.size(); ++k) {
    ByteReader r(d, frame_at[k], frame_at[k] + frame_len[k]);
    try {
      decode_frame(src, r, k, rep.header, rep.frames[k], produced_by);
    } catch (const ByteUnderflow& u) {
      src.corrupt(u.offset, "frame " + std::to_string(k) + ": record too short for its contents");
    }
    if (k > 0) rep.frames[k - 1].actions = produced_by;
  }
  ByteReader t(d, trailer_at, trailer_at + trailer_len);
  const uint32_t json_len = t.u32();
  if (json_len > trailer_len - kTrailerFixedBytes)
    src.corrupt(trailer_at, "trailer metrics JSON length " + std::to_string(json_len) +
                                " exceeds the record");
  const std::string_view mtext = t.view(json_len);
  const uint8_t term = t.u8(), trunc = t.u8();
  const uint32_t n_frames = t.u32();
  if (t.remaining() != 4) src.corrupt(t.pos(), "trailer record has unread bytes");
  if (term > 1 || trunc > 1) src.corrupt(trailer_at, "trailer flags are not 0 or 1");
  rep.terminated = term != 0;
  rep.truncated = trunc != 0;
  if (n_frames != frame_at.size())
    src.corrupt(trailer_at, "trailer says " + std::to_string(n_frames) + " frames, the file holds " +
                                std::to_string(frame_at.size()));
  const nlohmann::json mj = parse_json_text(src, mtext, kMaxTrailerDepth, "trailer metrics JSON");
  if (!mj.is_object()) src.fail("trailer metrics: expected a JSON object");
  rep.metrics[0] = metrics_from_json(src, field(src, mj, "metrics", "red"), "metrics.red");
  rep.metrics[1] = metrics_from_json(src, field(src, mj, "metrics", "blue"), "metrics.blue");
  return rep;
}

Recording read_recording(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    throw RecordingError(path + ": cannot open: " +
                      (ec ? ec.message() : std::string(std::strerror(ENOENT))));
  if (!std::filesystem::is_regular_file(st)) throw RecordingError(path + ": not a regular file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw RecordingError(path + ": cannot open: " + std::strerror(errno));
  std::vector<unsigned char> data;
  unsigned char chunk[1 << 16];
  size_t got;
  while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) data.insert(data.end(), chunk, chunk + got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw RecordingError(path + ": read error");
  return parse_recording(data, path);
}

// ---- verification ----------------------------------------------------------------

namespace {

bool same(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

struct Mismatch {
  std::string where;
  std::string msg;
  template <class T>
  bool check(const char* name, T recorded, T simulated) {
    bool eq;
    if constexpr (std::is_same_v<T, float>) eq = same(recorded, simulated);
    else eq = recorded == simulated;
    if (eq) return true;
    std::string a, b;
    if constexpr (std::is_same_v<T, float>) {
      a = fmt_float(recorded);
      b = fmt_float(simulated);
    } else {
      a = std::to_string(+recorded);
      b = std::to_string(+simulated);
    }
    msg = where + ": " + name + " recorded " + a + " but re-simulated " + b;
    return false;
  }
  // Row k of `recorded_rows` and of `simulated_rows` are the same field.
  template <class A, class B>
  bool check_item(std::span<const RecordingField<A>> recorded_rows, const A& recorded,
                  std::span<const RecordingField<B>> simulated_rows, const B& simulated) {
    for (size_t k = 0; k < recorded_rows.size(); ++k) {
      const RecordingField<A>& f = recorded_rows[k];
      const WireValue a = f.access.get(recorded), b = simulated_rows[k].access.get(simulated);
      if (!(f.wire == Wire::F32 ? check(f.name, a.f, b.f) : check(f.name, a.i, b.i))) return false;
    }
    return true;
  }
  template <class S>
  bool check_item(std::span<const RecordingField<S>> rows, const S& recorded, const S& simulated) {
    return check_item(rows, recorded, rows, simulated);
  }
};

std::string uav_name(const RecordingHeader& h, size_t i) {
  const int t = int(i) < h.team_size[0] ? 0 : 1;
  const int unit = t == 0 ? int(i) : int(i) - h.team_size[0];
  return std::string(team_name(t)) + " uav " + std::to_string(unit);
}

std::string compare_frame(const RecordingHeader& h, size_t k, const RecordingFrame& f,
                          const WorldState& s) {
  Mismatch m;
  const std::string fr = "frame " + std::to_string(k);
  m.where = fr;
  if (!m.check("step", f.step, s.step)) return m.msg;
  if (!m.check("uav count", f.uavs.size(), s.uavs.size())) return m.msg;
  for (size_t i = 0; i < f.uavs.size(); ++i) {
    const UavState &a = f.uavs[i], &b = s.uavs[i];
    m.where = fr + ": " + uav_name(h, i);
    if (!m.check_item(recording_uav_fields(), a, b)) return m.msg;
  }
  for (int t = 0; t < 2; ++t) {
    m.where = fr + ": " + team_name(t) + " picture";
    if (!m.check("track count", f.tracks[t].size(), s.tracks[t].size())) return m.msg;
    for (size_t e = 0; e < f.tracks[t].size(); ++e) {
      const Track &a = f.tracks[t][e], &b = s.tracks[t][e];
      m.where = fr + ": " + team_name(t) + " track of enemy " + std::to_string(e);
      if (!m.check_item(recording_track_fields(), a, b)) return m.msg;
    }
  }
  m.where = fr;
  if (!m.check("reward count", f.rewards.size(), s.reward.size())) return m.msg;
  for (size_t i = 0; i < f.rewards.size(); ++i) {
    m.where = fr + ": " + uav_name(h, i);
    if (!m.check("reward", f.rewards[i], s.reward[i])) return m.msg;
  }
  m.where = fr;
  if (!m.check("event count", f.events.size(), s.events.size())) return m.msg;
  for (size_t i = 0; i < f.events.size(); ++i) {
    const Event &a = f.events[i], &b = s.events[i];
    m.where = fr + ": event " + std::to_string(i) + " (" + event_name(a.type) + ")";
    if (!m.check_item(recording_event_fields(), a, b)) return m.msg;
  }
  m.where = fr + ": capture";
  if (!m.check_item(recording_capture_fields<RecordingFrame>(), f, recording_capture_fields<WorldState>(), s))
    return m.msg;
  return "";
}

}  // namespace

std::string verify_recording(const Recording& r) {
  if (r.frames.empty()) return "the replay has no frames";
  std::optional<Arena> arena;
  try {
    arena.emplace(r.header.scenario);
  } catch (const std::exception& e) {
    return std::string("cannot build the arena from the embedded scenario: ") + e.what();
  }
  arena->reset(r.header.seed);
  const size_t n = size_t(arena->num_uavs());
  if (std::string m = compare_frame(r.header, 0, r.frames[0], arena->state()); !m.empty()) return m;
  for (size_t k = 0; k + 1 < r.frames.size(); ++k) {
    const auto& acts = r.frames[k].actions;
    if (acts.size() != n)
      return "frame " + std::to_string(k) + ": " + std::to_string(acts.size()) +
             " recorded actions for " + std::to_string(n) + " UAVs";
    if (arena->state().done())
      return "frame " + std::to_string(k + 1) + ": the re-simulated episode ended at step " +
             std::to_string(arena->state().step) + " but the recording continues";
    arena->step(acts);
    if (std::string m = compare_frame(r.header, k + 1, r.frames[k + 1], arena->state()); !m.empty())
      return m;
  }
  const WorldState& s = arena->state();
  const std::string end = "end of episode";
  if (r.terminated != s.terminated || r.truncated != s.truncated)
    return end + ": recorded terminated=" + std::to_string(r.terminated) + " truncated=" +
           std::to_string(r.truncated) + ", re-simulated terminated=" + std::to_string(s.terminated) +
           " truncated=" + std::to_string(s.truncated);
  for (int t = 0; t < 2; ++t) {
    const EpisodeMetrics a = r.metrics[t], b = arena->metrics(t);
    const std::string w = end + ": " + team_name(t) + " metrics ";
    auto d = [&](const char* name, double x, double y) -> std::string {
      if (std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y)) return "";
      return w + name + " recorded " + fmt_double(x) + " but re-simulated " + fmt_double(y);
    };
    auto i = [&](const char* name, int x, int y) -> std::string {
      if (x == y) return "";
      return w + name + " recorded " + std::to_string(x) + " but re-simulated " + std::to_string(y);
    };
    for (const std::string& m :
         {d("average_reward", a.average_reward, b.average_reward),
          d("preservation", a.preservation, b.preservation),
          i("outcome", int(a.outcome), int(b.outcome)), i("captured", a.captured, b.captured),
          i("kills", a.kills, b.kills), i("losses", a.losses, b.losses),
          i("shots", a.shots, b.shots), i("hits", a.hits, b.hits),
          i("failed_attacks", a.failed_attacks, b.failed_attacks),
          i("detections", a.detections, b.detections), i("length", a.length, b.length),
          i("end_reason", int(a.end_reason), int(b.end_reason))})
      if (!m.empty()) return m;
  }
  return "";
}

// ---- exports ---------------------------------------------------------------------

namespace {

using J = nlohmann::ordered_json;

// The team-local slot of UAV `index` of a frame whose unit is on `team`.
int slot_of(int64_t team, size_t index, int n_red) { return team == 0 ? int(index) : int(index) - n_red; }

template <class S>
J json_value(const RecordingField<S>& f, WireValue v) {
  switch (f.text) {
    case Text::Number: return f.wire == Wire::F32 ? J(json_float(v.f)) : J(v.i);
    case Text::Flag: return J(v.i != 0);
    case Text::TeamName: return J(team_name(int(v.i)));
    case Text::UavTypeName: return J(UavType(v.i) == UavType::Fighter ? "fighter" : "recon");
    case Text::EventName: return J(event_name(EventType(v.i)));
  }
  return J();
}

template <class S>
std::string csv_value(const RecordingField<S>& f, WireValue v) {
  switch (f.text) {
    case Text::Number: return f.wire == Wire::F32 ? fmt_float(v.f) : std::to_string(v.i);
    case Text::Flag: return v.i != 0 ? "1" : "0";
    case Text::TeamName: return team_name(int(v.i));
    case Text::UavTypeName: return UavType(v.i) == UavType::Fighter ? "fighter" : "recon";
    case Text::EventName: return event_name(EventType(v.i));
  }
  return "";
}

// One item as a JSON object, its fields in export order (recording_fields.h
// Place); `index` and `n_red` give the slot that follows an Address field.
template <class S>
J item_json(std::span<const RecordingField<S>> rows, const S& item, size_t index = 0, int n_red = 0) {
  J j = J::object();
  for_each_in_export_order(rows, [&](const RecordingField<S>& f) {
    const WireValue v = f.access.get(item);
    j[f.name] = json_value(f, v);
    if (f.place == Place::Address) j["slot"] = slot_of(v.i, index, n_red);
  });
  return j;
}

template <class S>
J items_json(std::span<const RecordingField<S>> rows, const std::vector<S>& items) {
  J a = J::array();
  for (const S& item : items) a.push_back(item_json(rows, item));
  return a;
}

}  // namespace

std::string recording_to_json(const Recording& r) {
  const RecordingHeader& h = r.header;
  J out;
  out["format"] = "skyisle.replay.json";
  J& hj = out["header"];
  hj["format_version"] = h.format_version;
  hj["skyisle_version"] = h.skyisle_version;
  hj["seed"] = h.seed;
  hj["red_policy"] = h.red_policy;
  hj["blue_policy"] = h.blue_policy;
  hj["team_size"] = {h.team_size[0], h.team_size[1]};
  hj["scenario"] = J::parse(h.scenario_json);
  out["terminated"] = r.terminated;
  out["truncated"] = r.truncated;
  out["metrics"]["red"] = metrics_to_json(r.metrics[0]);
  out["metrics"]["blue"] = metrics_to_json(r.metrics[1]);
  // Frames are dumped one at a time (one compact line each), so the JSON tree in
  // memory is one frame, not the episode: a 13,000-step 7 v 7 export would
  // otherwise hold a ~0.4 GB DOM for a 100 MB text.
  std::string text = out.dump(1);
  text.pop_back();  // the closing '}'
  text += ",\n \"frames\": [\n";
  for (size_t fi = 0; fi < r.frames.size(); ++fi) {
    const RecordingFrame& f = r.frames[fi];
    J fj;
    fj["step"] = f.step;
    J uavs = J::array();
    for (size_t i = 0; i < f.uavs.size(); ++i)
      uavs.push_back(item_json(recording_uav_fields(), f.uavs[i], i, h.team_size[0]));
    fj["uavs"] = std::move(uavs);
    for (int t = 0; t < 2; ++t) fj["tracks"][team_name(t)] = items_json(recording_track_fields(), f.tracks[t]);
    fj["actions"] = items_json(recording_action_fields(), f.actions);
    J rew = J::array();
    for (float x : f.rewards) rew.push_back(json_float(x));
    fj["rewards"] = std::move(rew);
    fj["events"] = items_json(recording_event_fields(), f.events);
    fj["capture"] = item_json(recording_capture_fields<RecordingFrame>(), f);
    text += "  ";
    text += fj.dump();
    text += fi + 1 < r.frames.size() ? ",\n" : "\n";
  }
  text += " ]\n}\n";
  return text;
}

std::string recording_to_csv(const Recording& r) {
  std::string out = "step";
  for_each_in_export_order(recording_uav_fields(), [&](const RecordingField<UavState>& f) {
    if (!f.csv) return;
    out += ',';
    out += f.name;
    if (f.place == Place::Address) out += ",slot";
  });
  out += ",reward\n";
  const int n_red = r.header.team_size[0];
  for (const RecordingFrame& f : r.frames) {
    for (size_t i = 0; i < f.uavs.size(); ++i) {
      const UavState& u = f.uavs[i];
      out += std::to_string(f.step);
      for_each_in_export_order(recording_uav_fields(), [&](const RecordingField<UavState>& c) {
        if (!c.csv) return;
        const WireValue v = c.access.get(u);
        out += ',';
        out += csv_value(c, v);
        if (c.place == Place::Address) out += ',' + std::to_string(slot_of(v.i, i, n_red));
      });
      const float reward = i < f.rewards.size() ? f.rewards[i] : 0.0f;
      out += ',' + fmt_float(reward) + '\n';
    }
  }
  return out;
}

}  // namespace skyisle::sim
