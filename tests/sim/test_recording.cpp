// tests/sim/test_recording.cpp — the `.skyrep` recorder on real battles (format:
// sim/recording/recording.h): round trip against the live states, byte-identical files
// for identical inputs, re-simulation verify (and its failure on an altered action),
// truncated and corrupted real files, exports, and the writer's atomic rename.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/world/arena.h"
#include "sim/io/crc32.h"
#include "sim/world/random.h"
#include "sim/recording/recording.h"
#include "sim/recording/recording_fields.h"

namespace skyisle::sim {
namespace {

namespace fs = std::filesystem;

Scenario test_scenario(int n, int max_steps) {
  Scenario s;
  s.name = "replay_test";
  s.max_steps = max_steps;
  s.red.size = s.blue.size = n;
  s.red.recon = s.blue.recon = 2;
  Island isle;
  isle.name = "objective";
  isle.shape = IslandShape::Ellipse;
  isle.center = {400, 250};
  isle.size = {160, 100};
  isle.quasi = 0.15;
  isle.objective = true;
  s.islands.push_back(isle);
  // Spawn the sides close so a short episode already has detections and shots.
  s.red.spawn_center = Vec2{300, 250};
  s.blue.spawn_center = Vec2{500, 250};
  return s;
}

std::string temp_path(const std::string& name) {
  return (fs::path(::testing::TempDir()) / ("skyisle_replay_" + name)).string();
}

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// Random actions from the test's own generator (the policy module is not used).
void random_actions(Rng& rng, const Arena& a, std::vector<UavAction>& out) {
  const int k = a.scenario().ew.frequencies;
  out.assign(size_t(a.num_uavs()), UavAction{});
  for (size_t i = 0; i < out.size(); ++i) {
    const UavState& u = a.state().uavs[i];
    UavAction& act = out[i];
    act.roll_rate = rng.uniform(-1.0f, 1.0f);
    act.thrust = rng.uniform(-1.0f, 1.0f);
    act.radar = int16_t(rng.below(uint32_t(k + 1)));
    if (u.type == UavType::Fighter) {
      act.jammer = int16_t(rng.below(uint32_t(k + 2)));
      act.attack = int16_t(rng.below(uint32_t(a.team_size(other_team(u.team)) + 1)));
    }
  }
}

struct LiveEpisode {  // what the test saw while recording
  std::vector<WorldState> live;                 // state after each step (0 = reset)
  std::vector<std::vector<UavAction>> actions;  // actions of step k+1
  EpisodeMetrics metrics[2];
  bool terminated = false, truncated = false;
};

LiveEpisode record(const std::string& path, const Scenario& s, uint64_t seed, uint64_t action_seed) {
  LiveEpisode rec;
  Arena arena(s);
  arena.reset(seed);
  Rng rng(action_seed);
  RecordingWriter w;
  w.open(path, arena, "random", "random");
  rec.live.push_back(arena.state());
  std::vector<UavAction> acts;
  while (!arena.state().done()) {
    random_actions(rng, arena, acts);
    arena.step(acts);
    w.add_step(arena, acts);
    rec.live.push_back(arena.state());
    rec.actions.push_back(acts);
  }
  w.finish(arena);
  rec.metrics[0] = arena.metrics(0);
  rec.metrics[1] = arena.metrics(1);
  rec.terminated = arena.state().terminated;
  rec.truncated = arena.state().truncated;
  return rec;
}

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

// Every field of the recording table (sim/recording/recording_fields.h), floats bit for bit.
template <class S>
void expect_item_eq(std::span<const RecordingField<S>> rows, const S& a, const S& b, const std::string& where) {
  for (const RecordingField<S>& f : rows) {
    const WireValue x = f.access.get(a), y = f.access.get(b);
    EXPECT_EQ(x.i, y.i) << where << " " << f.name;
    EXPECT_EQ(bits(x.f), bits(y.f)) << where << " " << f.name;
  }
}
void expect_uav_eq(const UavState& a, const UavState& b, const std::string& where) {
  expect_item_eq(recording_uav_fields(), a, b, where);
}
void expect_track_eq(const Track& a, const Track& b, const std::string& where) {
  expect_item_eq(recording_track_fields(), a, b, where);
}

std::string error_of(const std::vector<unsigned char>& b) {
  try {
    parse_recording(b, "r.skyrep");
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "";
}

void fix_crc(std::vector<unsigned char>& b) {
  const uint32_t c = crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + size_t(i)] = uint8_t(c >> (8 * i));
}
uint32_t get_u32(const std::vector<unsigned char>& b, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(b[at + size_t(i)]) << (8 * i);
  return v;
}
// Payload offset of frame record k (walks the framing as documented in recording.h).
size_t frame_payload(const std::vector<unsigned char>& b, int k) {
  size_t at = 16 + get_u32(b, 12);
  for (int i = 0; i < k; ++i) at += 5 + get_u32(b, at + 1);
  EXPECT_EQ(b[at], 'F');
  return at + 5;
}

class RecordingOnBattle : public ::testing::Test {
 protected:
  static constexpr int kN = 5;
  Scenario scenario = test_scenario(kN, 120);
  std::string path = temp_path(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".skyrep");
  void TearDown() override {
    std::remove(path.c_str());
    std::remove((path + ".tmp").c_str());
  }
};

TEST_F(RecordingOnBattle, RoundTripEqualsLiveStates) {
  const LiveEpisode rec = record(path, scenario, 42, 7);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Recording r = read_recording(path);

  EXPECT_EQ(r.header.format_version, 1u);
  EXPECT_EQ(r.header.skyisle_version, SKYISLE_VERSION);
  EXPECT_EQ(r.header.seed, 42u);
  EXPECT_EQ(r.header.red_policy, "random");
  EXPECT_EQ(r.header.blue_policy, "random");
  EXPECT_EQ(r.header.team_size[0], kN);
  EXPECT_EQ(r.header.team_size[1], kN);
  EXPECT_EQ(r.header.scenario_json, scenario_to_json(scenario));
  EXPECT_EQ(r.header.scenario.name, "replay_test");
  EXPECT_EQ(r.header.scenario.max_steps, 120);

  ASSERT_EQ(r.frames.size(), rec.live.size());
  size_t events = 0, detects = 0;
  for (size_t k = 0; k < r.frames.size(); ++k) {
    const RecordingFrame& f = r.frames[k];
    const WorldState& s = rec.live[k];
    const std::string at = "frame " + std::to_string(k);
    EXPECT_EQ(f.step, int(k));
    EXPECT_EQ(f.step, s.step);
    ASSERT_EQ(f.uavs.size(), size_t(2 * kN));
    for (size_t i = 0; i < f.uavs.size(); ++i) expect_uav_eq(f.uavs[i], s.uavs[i], at + " uav " + std::to_string(i));
    for (int t = 0; t < 2; ++t) {
      ASSERT_EQ(f.tracks[t].size(), s.tracks[t].size());
      for (size_t e = 0; e < f.tracks[t].size(); ++e)
        expect_track_eq(f.tracks[t][e], s.tracks[t][e], at + " track " + std::to_string(t));
    }
    ASSERT_EQ(f.rewards.size(), s.reward.size()) << at;
    for (size_t i = 0; i < f.rewards.size(); ++i) EXPECT_EQ(bits(f.rewards[i]), bits(s.reward[i])) << at;
    ASSERT_EQ(f.events.size(), s.events.size()) << at;
    for (size_t i = 0; i < f.events.size(); ++i) {
      expect_item_eq(recording_event_fields(), f.events[i], s.events[i], at + " event " + std::to_string(i));
      detects += f.events[i].type == EventType::Detect;
    }
    events += f.events.size();
    EXPECT_EQ(f.capture_holder, s.capture_holder) << at;
    EXPECT_EQ(bits(f.capture_progress), bits(s.capture_progress)) << at;
    EXPECT_EQ(f.contested, s.contested) << at;
    EXPECT_EQ(f.captured_by, s.captured_by) << at;
    // Frame k carries the actions that led to frame k+1; the last has none.
    if (k + 1 < r.frames.size()) {
      ASSERT_EQ(f.actions.size(), size_t(2 * kN)) << at;
      for (size_t i = 0; i < f.actions.size(); ++i)
        expect_item_eq(recording_action_fields(), f.actions[i], rec.actions[k][i], at + " action " + std::to_string(i));
    } else {
      EXPECT_TRUE(f.actions.empty());
    }
  }
  // The battle was not empty: the comparison above covered real events.
  EXPECT_GT(events, 10u);
  EXPECT_GT(detects, 0u);
  EXPECT_EQ(r.terminated, rec.terminated);
  EXPECT_EQ(r.truncated, rec.truncated);
  EXPECT_TRUE(r.terminated || r.truncated);
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(r.metrics[t].average_reward, rec.metrics[t].average_reward);
    EXPECT_EQ(r.metrics[t].preservation, rec.metrics[t].preservation);
    EXPECT_EQ(r.metrics[t].outcome, rec.metrics[t].outcome);
    EXPECT_EQ(r.metrics[t].kills, rec.metrics[t].kills);
    EXPECT_EQ(r.metrics[t].losses, rec.metrics[t].losses);
    EXPECT_EQ(r.metrics[t].shots, rec.metrics[t].shots);
    EXPECT_EQ(r.metrics[t].failed_attacks, rec.metrics[t].failed_attacks);
    EXPECT_EQ(r.metrics[t].detections, rec.metrics[t].detections);
    EXPECT_EQ(r.metrics[t].length, rec.metrics[t].length);
    EXPECT_EQ(r.metrics[t].end_reason, rec.metrics[t].end_reason);
  }
}

TEST_F(RecordingOnBattle, SameInputsGiveByteIdenticalFiles) {
  const std::string b = path + ".b";
  const std::string c = path + ".c";
  record(path, scenario, 5, 9);
  record(b, scenario, 5, 9);
  record(c, scenario, 5, 10);  // other actions
  const auto fa = file_bytes(path), fb = file_bytes(b), fc = file_bytes(c);
  std::remove(b.c_str());
  std::remove(c.c_str());
  ASSERT_GT(fa.size(), 1000u);
  EXPECT_TRUE(fa == fb) << "same scenario, seed and actions must give identical bytes";
  EXPECT_FALSE(fa == fc);
}

TEST_F(RecordingOnBattle, VerifyReSimulatesEveryFrame) {
  record(path, scenario, 11, 3);
  const Recording r = read_recording(path);
  EXPECT_EQ(verify_recording(r), "");
}

TEST_F(RecordingOnBattle, VerifyPassesWithNoiseDelayAndMissileFlight) {
  // Sensor noise draws from the arena's RNG; missile delay keeps shots in flight:
  // both must be reproduced from seed + actions alone.
  scenario.sensing.position_noise = 2.0;
  scenario.sensing.comm_delay_steps = 2;
  scenario.combat.missile_delay_steps = 3;
  record(path, scenario, 77, 78);
  EXPECT_EQ(verify_recording(read_recording(path)), "");
}

TEST_F(RecordingOnBattle, VerifyNamesTheFrameOfAnAlteredAction) {
  record(path, scenario, 11, 3);
  const float original = read_recording(path).frames[4].actions[0].roll_rate;
  ASSERT_NE(original, 0.0f);
  auto b = file_bytes(path);
  // File frame 5 holds the actions that produced frame 5. Flip the sign bit of red
  // uav 0's roll_rate (byte 3 of the f32) and re-seal the checksum.
  const size_t p = frame_payload(b, 5);
  const size_t actions = p + 4 + 2 + size_t(2 * kN) * item_bytes(recording_uav_fields()) +
                         2 * (2 + size_t(kN) * item_bytes(recording_track_fields()));
  ASSERT_EQ(b[actions] | (b[actions + 1] << 8), 2 * kN);
  b[actions + 2 + 3] ^= 0x80;
  fix_crc(b);
  write_bytes(path, b);
  const Recording r = read_recording(path);  // structurally fine now
  EXPECT_EQ(r.frames[4].actions[0].roll_rate, -original);
  const std::string m = verify_recording(r);
  EXPECT_EQ(m.rfind("frame 5: red uav 0: ", 0), 0u) << m;
  EXPECT_NE(m.find("recorded"), std::string::npos) << m;
}

TEST_F(RecordingOnBattle, TruncatedAtManyPointsIsAnErrorNotACrash) {
  record(path, scenario, 21, 22);
  const auto b = file_bytes(path);
  int checked = 0;
  for (size_t cut = 0; cut < b.size(); cut += 97) {
    std::vector<unsigned char> t(b.begin(), b.begin() + long(cut));
    const std::string e = error_of(t);
    if (cut == 0) {
      EXPECT_NE(e.find("empty file"), std::string::npos) << e;
    } else {
      EXPECT_EQ(e.rfind("r.skyrep: truncated at byte ", 0), 0u) << "cut " << cut << ": " << e;
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // One byte short: the checksum's last byte is missing, inside the trailer.
  std::vector<unsigned char> t(b.begin(), b.end() - 1);
  EXPECT_NE(error_of(t).find("file ends inside a trailer record"), std::string::npos) << error_of(t);
}

TEST_F(RecordingOnBattle, FlippedBytesAreErrors) {
  record(path, scenario, 31, 32);
  const auto good = file_bytes(path);
  for (size_t i = 0; i < good.size(); i += 211) {
    auto b = good;
    b[i] ^= 0x04;
    EXPECT_NE(error_of(b), "") << "byte " << i;
  }
  // A flip inside a frame's UAV data keeps the framing intact: checksum error.
  auto b = good;
  b[frame_payload(b, 7) + 10] ^= 0x01;
  EXPECT_EQ(error_of(b).rfind("r.skyrep: checksum mismatch (stored 0x", 0), 0u) << error_of(b);
  auto m = good;
  m[2] = 'Z';
  EXPECT_EQ(error_of(m), "r.skyrep: not a skyisle replay (bad magic)");
}

TEST_F(RecordingOnBattle, ForgedCountsWithValidChecksumAreRejected) {
  record(path, scenario, 41, 42);
  const auto good = file_bytes(path);
  // Frame 0's event count, set to 2^32-1 with the checksum re-sealed.
  auto b = good;
  const size_t p = frame_payload(b, 0);
  size_t at = p + 4 + 2 + size_t(2 * kN) * item_bytes(recording_uav_fields()) +
              2 * (2 + size_t(kN) * item_bytes(recording_track_fields())) + 2;  // past A = 0
  const size_t rewards = size_t(b[at] | (b[at + 1] << 8));
  at += 2 + rewards * 4;
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = 0xFF;
  fix_crc(b);
  EXPECT_NE(error_of(b).find("frame 0: 4294967295 events do not fit in the record"), std::string::npos)
      << error_of(b);
  // A UAV count that disagrees with the header's teams.
  auto u = good;
  u[p + 4] = 99;
  fix_crc(u);
  EXPECT_NE(error_of(u).find("99 UAVs where the header's teams have 10"), std::string::npos) << error_of(u);
}

TEST_F(RecordingOnBattle, WriterNeverLeavesAHalfWrittenPath) {
  {
    Arena arena(scenario);
    arena.reset(3);
    RecordingWriter w;
    w.open(path, arena, "idle", "idle");
    std::vector<UavAction> acts(size_t(arena.num_uavs()));
    for (int k = 0; k < 100; ++k) {  // < max_steps 120: the episode is still running
      arena.step(acts);
      w.add_step(arena, acts);
    }
    EXPECT_FALSE(fs::exists(path));
    ASSERT_TRUE(fs::exists(path + ".tmp"));
    // What a killed process would leave: a readable prefix, reported as truncated.
    const auto partial = file_bytes(path + ".tmp");
    EXPECT_GT(partial.size(), 64u * 800u);  // flushed every 64 frames (~850 bytes each)
    EXPECT_EQ(error_of(partial).rfind("r.skyrep: truncated at byte ", 0), 0u) << error_of(partial);
    // Misuse is an error, not a corrupt file.
    EXPECT_THROW(w.add_step(arena, std::span<const UavAction>(acts).first(3)), RecordingError);
  }
  // Destroyed without finish(): nothing is left behind.
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(RecordingOnBattle, AddStepMustFollowEachArenaStep) {
  Arena arena(scenario);
  arena.reset(3);
  RecordingWriter w;
  EXPECT_THROW(w.add_step(arena, {}), RecordingError);
  w.open(path, arena, "idle", "idle");
  std::vector<UavAction> acts(size_t(arena.num_uavs()));
  arena.step(acts);
  arena.step(acts);  // a step the recorder did not see
  EXPECT_THROW(w.add_step(arena, acts), RecordingError);
}

TEST_F(RecordingOnBattle, CsvAndJsonExports) {
  record(path, scenario, 51, 52);
  const Recording r = read_recording(path);
  const std::string csv = recording_to_csv(r);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,team,slot,type,alive,x,y,heading,roll,speed,hp,missiles,radar,jammer,reward");
  size_t rows = 0;
  std::string row_b3;  // frame 3, blue slot 1
  while (std::getline(in, line)) {
    if (rows == 3 * size_t(2 * kN) + size_t(kN) + 1) row_b3 = line;
    ++rows;
  }
  EXPECT_EQ(rows, r.frames.size() * size_t(2 * kN));
  std::istringstream fields(row_b3);
  std::vector<std::string> f;
  for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
  ASSERT_EQ(f.size(), 15u) << row_b3;
  const UavState& u = r.frames[3].uavs[size_t(kN) + 1];
  EXPECT_EQ(f[0], "3");
  EXPECT_EQ(f[1], "blue");
  EXPECT_EQ(f[2], "1");
  EXPECT_EQ(std::stof(f[5]), u.x);  // shortest round-trip text reads back exactly
  EXPECT_EQ(std::stof(f[7]), u.heading);
  EXPECT_EQ(std::stof(f[14]), r.frames[3].rewards.empty() ? 0.0f : r.frames[3].rewards[size_t(kN) + 1]);

  const auto j = nlohmann::json::parse(recording_to_json(r));
  EXPECT_EQ(j["header"]["seed"].get<uint64_t>(), 51u);
  EXPECT_EQ(j["header"]["scenario"]["name"], "replay_test");
  ASSERT_EQ(j["frames"].size(), r.frames.size());
  EXPECT_EQ(j["frames"][3]["uavs"][size_t(kN) + 1]["x"].get<float>(), u.x);
  EXPECT_EQ(j["frames"][3]["uavs"][size_t(kN) + 1]["team"], "blue");
  EXPECT_EQ(j["frames"][0]["actions"].size(), size_t(2 * kN));
  EXPECT_EQ(j["frames"].back()["actions"].size(), 0u);
  EXPECT_EQ(j["metrics"]["red"]["length"].get<int>(), r.metrics[0].length);
}

// The committed fixture (rule vs rule on scenarios/default.json, max_steps 50,
// seed 1; see tests/data/replays/README.md) keeps reading: a change of the byte
// layout without a format version bump breaks this test.
TEST(RecordingRead, CommittedMidBattleFixture) {
  const Recording r = read_recording(std::string(SKYISLE_TEST_DATA) + "/replays/mid_battle_7v7.skyrep");
  EXPECT_EQ(r.header.team_size[0], 7);
  EXPECT_EQ(r.header.team_size[1], 7);
  EXPECT_EQ(r.header.red_policy, "rule");
  EXPECT_EQ(r.header.blue_policy, "rule");
  EXPECT_EQ(r.header.scenario.name, "default");
  EXPECT_EQ(r.header.scenario.max_steps, 50);
  ASSERT_EQ(r.frames.size(), 51u);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  int alive_end = 0;
  for (const UavState& u : r.frames.back().uavs) alive_end += u.alive;
  EXPECT_EQ(alive_end, 14 - r.metrics[0].losses - r.metrics[1].losses);
  EXPECT_GT(r.metrics[0].kills + r.metrics[1].kills, 0);  // mid battle: shots have landed
  EXPECT_LT(alive_end, 14);
  EXPECT_GT(alive_end, 0);
}

TEST(RecordingRead, MissingFileAndDirectory) {
  try {
    read_recording("/nonexistent/dir/x.skyrep");
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/x.skyrep: cannot open: No such file or directory");
  }
  try {
    read_recording(::testing::TempDir());
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos);
  }
}

}  // namespace
}  // namespace skyisle::sim
