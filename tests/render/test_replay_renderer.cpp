// tests/render/test_replay_renderer.cpp — replay -> PNG frames: selection of
// frames, file names, determinism, and the errors for bad options.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "render/frame_renderer.h"
#include "render/frame_selection.h"
#include "render/video_writer.h"
#include "render/png_writer.h"
#include "render/replay_renderer.h"
#include "tests/render/fixtures.h"

namespace skyisle::render {
namespace {

namespace fs = std::filesystem;

// Six frames of two formations closing in, in memory (no replay file needed).
sim::Recording tiny_replay() {
  sim::Recording r;
  r.header.scenario = testing::one_island_scenario(3);
  r.header.team_size[0] = r.header.team_size[1] = 3;
  sim::WorldState w = testing::battle_state(3);
  for (int k = 0; k < 6; ++k) {
    sim::RecordingFrame f;
    f.step = k;
    for (auto& u : w.uavs) u.x += (u.team == 0 ? 10.0f : -10.0f);
    f.uavs = w.uavs;
    f.tracks[0] = w.tracks[0];
    f.tracks[1] = w.tracks[1];
    f.rewards.assign(w.uavs.size(), 0.5f);
    r.frames.push_back(f);
  }
  r.truncated = true;
  return r;
}

std::string fresh_dir(const std::string& name) {
  std::string d = std::string(SKYISLE_TEST_OUTPUT) + "/" + name;
  fs::remove_all(d);
  return d;
}

TEST(FrameSelection, EveryKthFromTheFirstAndAlwaysTheLast) {
  // A won battle of 284 frames (steps 0..283) drawn with --every 5.
  FrameSelection s{0, 283, 5};
  EXPECT_TRUE(s.contains(0));
  EXPECT_TRUE(s.contains(280));
  EXPECT_FALSE(s.contains(281));
  EXPECT_TRUE(s.contains(283));   // the final frame, with its result banner
  EXPECT_FALSE(s.contains(284));
  EXPECT_EQ(s.count(), 58);       // 0, 5, ..., 280, and 283
  int n = 0;
  for (int i = 0; i <= 283; ++i) n += s.contains(i) ? 1 : 0;
  EXPECT_EQ(n, s.count());
  // A length on the stride adds nothing.
  EXPECT_EQ((FrameSelection{0, 280, 5}.count()), 57);
  // --from/--to: the last frame of the range, not of the battle.
  FrameSelection r{3, 20, 4};
  EXPECT_TRUE(r.contains(3));
  EXPECT_FALSE(r.contains(2));
  EXPECT_TRUE(r.contains(19));
  EXPECT_TRUE(r.contains(20));
  EXPECT_FALSE(r.contains(21));
  EXPECT_EQ(r.count(), 6);        // 3, 7, 11, 15, 19, 20
  EXPECT_EQ((FrameSelection{5, 5, 7}.count()), 1);
}

TEST(ReplayRenderer, WritesEveryKthFrameNamedByStep) {
  RenderOptions o;
  o.width = 320, o.height = 200, o.every = 2;
  o.frames_dir = fresh_dir("every2");
  int calls = 0, last_total = 0;
  RenderReport rep = render_replay_to_frames(tiny_replay(), o, [&](int done, int total) {
    ++calls;
    last_total = total;
    EXPECT_EQ(done, calls);
  });
  // 0, 2, 4 and the last frame, 5.
  EXPECT_EQ(rep.frames, 4);
  EXPECT_EQ(rep.pngs, 4);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(last_total, 4);
  for (const char* f : {"frame_000000.png", "frame_000002.png", "frame_000004.png", "frame_000005.png"}) {
    Image img = read_png(o.frames_dir + "/" + f);
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 200);
  }
  EXPECT_FALSE(fs::exists(o.frames_dir + "/frame_000001.png"));
}

// The won battle's last frame (step 283, not on the stride of 5) is written,
// and it is the frame render_replay_frame draws, with the result banner.
TEST(ReplayRenderer, TheBattlesLastFrameIsDrawnWhateverTheStride) {
  const sim::Recording r = sim::read_recording(std::string(SKYISLE_TEST_DATA) + "/render/capture_5v5.skyrep");
  ASSERT_EQ(r.frames.back().step, 283);
  ASSERT_TRUE(r.terminated);
  RenderOptions o;
  o.width = 320, o.height = 200, o.every = 5, o.from = 260;
  o.frames_dir = fresh_dir("last_frame_every5");
  RenderReport rep = render_replay_to_frames(r, o);
  EXPECT_EQ(rep.frames, 6);  // 260, 265, ..., 280, 283
  EXPECT_FALSE(fs::exists(o.frames_dir + "/frame_000285.png"));
  ASSERT_TRUE(fs::exists(o.frames_dir + "/frame_000283.png"));
  EXPECT_EQ(read_png(o.frames_dir + "/frame_000283.png").rgba, render_replay_frame(r, 283, 320, 200).rgba);
}

TEST(ReplayRenderer, FromToSelectsARange) {
  RenderOptions o;
  o.width = 160, o.height = 100, o.from = 2, o.to = 3;
  o.frames_dir = fresh_dir("range");
  RenderReport rep = render_replay_to_frames(tiny_replay(), o);
  EXPECT_EQ(rep.frames, 2);
  EXPECT_TRUE(fs::exists(o.frames_dir + "/frame_000002.png"));
  EXPECT_TRUE(fs::exists(o.frames_dir + "/frame_000003.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(o.frames_dir), fs::directory_iterator{}), 2);
}

TEST(ReplayRenderer, SameFrameGivesIdenticalPixels) {
  sim::Recording r = tiny_replay();
  Image a = render_replay_frame(r, 4, 320, 200), b = render_replay_frame(r, 4, 320, 200);
  EXPECT_EQ(a.rgba, b.rgba);
  Image c = render_replay_frame(r, 5, 320, 200);
  EXPECT_NE(a.rgba, c.rgba);  // the units moved
}

TEST(ReplayRenderer, OneContextServesManySizes) {
  GlRenderer gl(64, 64);
  FrameRenderer fr(testing::one_island_scenario(3), default_palette(), &gl);
  sim::WorldState w = testing::battle_state(3);
  Image img;
  for (auto [wd, ht] : {std::pair{640, 400}, std::pair{101, 77}, std::pair{1280, 720}}) {
    fr.render(view_of(w), fr.scene().default_camera(wd, ht), img);
    EXPECT_EQ(img.width, wd);
    EXPECT_EQ(img.height, ht);
    // The corner is the background colour, the map centre is island or water.
    const uint8_t* p = img.pixel(0, ht - 1);
    EXPECT_EQ(p[0], default_palette().background.r);
    EXPECT_EQ(p[2], default_palette().background.b);
  }
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Encoders on other threads must not change a byte: two pipelined renders and
// one on the GL thread alone give identical PNG files.
TEST(ReplayRenderer, TwoRendersGiveIdenticalPngBytes) {
  const sim::Recording r = tiny_replay();
  std::vector<std::string> dirs;
  for (int threads : {3, 3, 0, 1}) {
    RenderOptions o;
    o.width = 320, o.height = 200, o.encode_threads = threads;
    o.frames_dir = fresh_dir("same_bytes_" + std::to_string(dirs.size()));
    RenderReport rep = render_replay_to_frames(r, o);
    EXPECT_EQ(rep.pngs, 6);
    dirs.push_back(o.frames_dir);
  }
  for (int k = 0; k < 6; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", k);
    const std::string first = file_bytes(dirs[0] + name);
    ASSERT_GT(first.size(), 100u) << name;
    for (size_t d = 1; d < dirs.size(); ++d) EXPECT_EQ(first, file_bytes(dirs[d] + name)) << dirs[d] << name;
    // And the pixels are the frame `render_replay_frame` draws.
    EXPECT_EQ(read_png(dirs[0] + name).rgba, render_replay_frame(r, k, 320, 200).rgba) << name;
  }
}

// The video thread gets the frames in order: the pipelined .mp4 is byte for
// byte the one written from the GL thread (H.264 is deterministic for the same
// input frames in the same order), and has every frame.
TEST(ReplayRenderer, PipelinedVideoIsTheSerialVideo) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not on PATH";
  const sim::Recording r = tiny_replay();
  std::string dir = fresh_dir("video_order");
  std::vector<std::string> bytes;
  for (int threads : {0, 3}) {
    RenderOptions o;
    o.width = 160, o.height = 100, o.encode_threads = threads;
    o.video_path = dir + "/t" + std::to_string(threads) + ".mp4";
    o.frames_dir = dir + "/frames" + std::to_string(threads);  // PNGs and video at once
    RenderReport rep = render_replay_to_frames(r, o);
    EXPECT_EQ(rep.video_frames, 6);
    EXPECT_EQ(rep.pngs, 6);
    bytes.push_back(file_bytes(o.video_path));
  }
  ASSERT_GT(bytes[0].size(), 100u);
  EXPECT_EQ(bytes[0], bytes[1]);
}

// A write failing on an encoder thread stops the job with the file's name.
TEST(ReplayRenderer, EncoderThreadErrorsReachTheCaller) {
  RenderOptions o;
  o.width = 160, o.height = 100, o.encode_threads = 2;
  o.frames_dir = fresh_dir("thread_error");
  fs::create_directories(o.frames_dir + "/frame_000003.png.tmp");  // fopen of the temp file fails
  try {
    render_replay_to_frames(tiny_replay(), o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("frame_000003.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.frames_dir + "/frame_000003.png"));
}

TEST(ReplayRenderer, BadOptionsAreClearErrorsBeforeAnythingIsWritten) {
  sim::Recording r = tiny_replay();
  RenderOptions o;
  o.frames_dir = "/proc/skyisle_not_writable/frames";
  try {
    render_replay_to_frames(r, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/skyisle_not_writable/frames: cannot create output folder"),
              std::string::npos) << e.what();
  }
  o.frames_dir = fresh_dir("bad");
  o.from = 9;
  EXPECT_THROW(render_replay_to_frames(r, o), std::runtime_error);
  o.from = 3, o.to = 1;
  EXPECT_THROW(render_replay_to_frames(r, o), std::runtime_error);
  o.from = 0, o.to = -1, o.every = 0;
  EXPECT_THROW(render_replay_to_frames(r, o), std::runtime_error);
  EXPECT_FALSE(fs::exists(o.frames_dir + "/frame_000000.png"));
}

}  // namespace
}  // namespace skyisle::render
