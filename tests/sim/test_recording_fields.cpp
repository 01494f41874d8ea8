// tests/sim/test_recording_fields.cpp — the recording field table
// (sim/recording/recording_fields.h) against the version-1 file format: every item's byte
// count, and the frame records of a committed file and of a fresh one walked with
// the table's sizes. A row added, removed or retyped without a format version bump
// fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "sim/world/arena.h"
#include "sim/io/binary_io.h"
#include "sim/recording/recording.h"
#include "sim/recording/recording_fields.h"
#include "tests/sim/world_fixtures.h"

namespace skyisle::sim {
namespace {

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class S>
std::set<std::string> names(std::span<const RecordingField<S>> rows) {
  std::set<std::string> n;
  for (const auto& f : rows) n.insert(f.name);
  return n;
}

TEST(RecordingFields, ItemBytesAreTheVersion1Layout) {
  // sim/recording/recording.h documents these sizes; a change is a new format version.
  EXPECT_EQ(item_bytes(recording_uav_fields()), 41u);
  EXPECT_EQ(item_bytes(recording_track_fields()), 24u);
  EXPECT_EQ(item_bytes(recording_action_fields()), 14u);
  EXPECT_EQ(item_bytes(recording_event_fields()), 10u);
  EXPECT_EQ(item_bytes(recording_capture_fields<WorldState>()), 7u);
}

TEST(RecordingFields, NamesAreUniqueAndBothCaptureTablesAgree) {
  EXPECT_EQ(names(recording_uav_fields()).size(), recording_uav_fields().size());
  EXPECT_EQ(names(recording_track_fields()).size(), recording_track_fields().size());
  EXPECT_EQ(names(recording_action_fields()).size(), recording_action_fields().size());
  EXPECT_EQ(names(recording_event_fields()).size(), recording_event_fields().size());
  const auto w = recording_capture_fields<WorldState>();
  const auto f = recording_capture_fields<RecordingFrame>();
  ASSERT_EQ(w.size(), f.size());
  for (size_t k = 0; k < w.size(); ++k) {
    EXPECT_STREQ(w[k].name, f[k].name);
    EXPECT_EQ(w[k].wire, f[k].wire);
    EXPECT_EQ(w[k].text, f[k].text);
  }
}

TEST(RecordingFields, AccessRoundTripsEveryMember) {
  UavState u;
  u.x = -0.0f;
  u.type = UavType::Recon;
  u.team = 1;
  u.alive = true;
  u.death_step = -1;
  u.radar_range = 1e-42f;  // subnormal: the wire value keeps the bits
  UavState back;
  for (const auto& f : recording_uav_fields()) f.access.set(back, f.access.get(u));
  EXPECT_TRUE(std::signbit(back.x));
  EXPECT_EQ(back.type, UavType::Recon);
  EXPECT_EQ(back.team, 1);
  EXPECT_TRUE(back.alive);
  EXPECT_EQ(back.death_step, -1);
  EXPECT_EQ(back.radar_range, 1e-42f);
}

// Walks every frame record of a .skyrep with the table's item sizes and the
// counts the record states; each must end exactly where its length says, so
// what the reader consumes per item is what the table says it is.
void expect_frames_sized_by_the_table(const std::vector<unsigned char>& b, size_t expected_frames) {
  ByteReader top(b.data(), 12, b.size());
  const uint32_t header_len = top.u32();
  top.skip(header_len);
  size_t frames = 0;
  while (true) {
    const uint8_t tag = top.u8();
    const uint32_t len = top.u32();
    if (tag != 'F') break;
    ByteReader r(b.data(), top.pos(), top.pos() + len);
    r.skip(4);  // step
    const size_t n_uavs = r.u16();
    r.skip(n_uavs * item_bytes(recording_uav_fields()));
    for (int t = 0; t < 2; ++t) r.skip(r.u16() * item_bytes(recording_track_fields()));
    r.skip(r.u16() * item_bytes(recording_action_fields()));
    r.skip(r.u16() * 4u);  // rewards
    r.skip(r.u32() * item_bytes(recording_event_fields()));
    r.skip(item_bytes(recording_capture_fields<RecordingFrame>()));
    EXPECT_TRUE(r.at_end()) << "frame " << frames << ": " << r.remaining() << " bytes left";
    top.skip(len);
    ++frames;
  }
  EXPECT_EQ(frames, expected_frames);
}

TEST(RecordingFields, CommittedFileIsSizedByTheTable) {
  const std::string path = std::string(SKYISLE_TEST_DATA) + "/replays/mid_battle_7v7.skyrep";
  expect_frames_sized_by_the_table(file_bytes(path), read_recording(path).frames.size());
}

TEST(RecordingFields, FreshFileIsSizedByTheTable) {
  // A close fight, so the file holds tracks, events and capture progress.
  Scenario s = testing::duel_scenario(3, 1);
  s.max_steps = 40;
  Arena arena(s);
  arena.reset(3);
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "skyisle_fields.skyrep").string();
  RecordingWriter w;
  w.open(path, arena, "idle", "idle");
  std::vector<UavAction> acts = testing::idle_actions(arena);
  for (UavAction& a : acts) {
    a.radar = 1;
    a.attack = 1;
  }
  while (!arena.state().done()) {
    arena.step(acts);
    w.add_step(arena, acts);
  }
  w.finish(arena);
  const Recording r = read_recording(path);
  expect_frames_sized_by_the_table(file_bytes(path), r.frames.size());
  EXPECT_EQ(r.frames.size(), 41u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace skyisle::sim
