// tests/render/test_video_writer.cpp — frames piped to ffmpeg; ffprobe counts them.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "render/video_writer.h"

namespace skyisle::render {
namespace {

std::string out_dir() {
  std::string d = std::string(SKYISLE_TEST_OUTPUT) + "/video";
  std::filesystem::create_directories(d);
  return d;
}

int ffprobe_frames(const std::string& path) {
  std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                    "-of default=nokey=1:noprint_wrappers=1 '" + path + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[64] = {0};
  int n = -1;
  if (fgets(buf, sizeof buf, p)) n = std::atoi(buf);
  pclose(p);
  return n;
}

void write_frames(const std::string& path, int w, int h, int count) {
  VideoWriter v(path, w, h, 10);
  Image img(w, h);
  for (int k = 0; k < count; ++k) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        uint8_t* p = img.pixel(x, y);
        p[0] = uint8_t(x + k * 20), p[1] = uint8_t(y * 2), p[2] = uint8_t(k * 25), p[3] = 255;
      }
    v.add_frame(img);
  }
  EXPECT_EQ(v.frames(), count);
  v.finish();
}

TEST(VideoWriter, Mp4HasTheFramesWeWrote) {
  if (find_on_path("ffmpeg").empty() || find_on_path("ffprobe").empty()) GTEST_SKIP() << "ffmpeg absent";
  std::string path = out_dir() + "/ten.mp4";
  std::filesystem::remove(path);
  write_frames(path, 96, 63, 10);  // odd height: padded to even for yuv420p
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
  EXPECT_EQ(ffprobe_frames(path), 10);
}

// The RGBA -> yuv420p conversion of even-sized .mp4 frames gives the BT.601
// limited-range values of the primaries (the ones swscale gives).
TEST(VideoWriter, Yuv420pConversionGivesBt601Values) {
  struct Case {
    uint8_t r, g, b, y, u, v;
  } cases[] = {{255, 255, 255, 235, 128, 128}, {0, 0, 0, 16, 128, 128}, {255, 0, 0, 82, 90, 240},
               {0, 255, 0, 145, 54, 34},      {0, 0, 255, 41, 240, 110}};
  for (const Case& c : cases) {
    Image img(4, 2);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 4; ++x) {
        uint8_t* p = img.pixel(x, y);
        p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 255;
      }
    std::vector<uint8_t> out(4 * 2 * 3 / 2);
    VideoWriter::rgba_to_yuv420p(img, out.data());
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(out[size_t(i)], c.y, 1) << int(c.r) << "," << int(c.g) << "," << int(c.b);
    for (int i = 8; i < 10; ++i) EXPECT_NEAR(out[size_t(i)], c.u, 1) << int(c.r) << "," << int(c.g) << "," << int(c.b);
    for (int i = 10; i < 12; ++i) EXPECT_NEAR(out[size_t(i)], c.v, 1) << int(c.r) << "," << int(c.g) << "," << int(c.b);
  }
}

// An even-sized .mp4 goes through that conversion: decoded, its picture is the
// one we drew (red above, blue below; rows not flipped, planes not swapped).
TEST(VideoWriter, EvenSizedMp4DecodesToTheColoursWeDrew) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg absent";
  const int W = 64, H = 48;
  std::string path = out_dir() + "/halves.mp4";
  std::filesystem::remove(path);
  {
    VideoWriter v(path, W, H, 10);
    Image img(W, H);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        uint8_t* p = img.pixel(x, y);
        const bool top = y < H / 2;
        p[0] = top ? 220 : 20, p[1] = 30, p[2] = top ? 20 : 220, p[3] = 255;
      }
    for (int k = 0; k < 3; ++k) v.add_frame(img);
    v.finish();
  }
  std::string cmd = "ffmpeg -v error -i '" + path + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::vector<uint8_t> rgb(size_t(W) * H * 3);
  const size_t got = fread(rgb.data(), 1, rgb.size(), p);
  pclose(p);
  ASSERT_EQ(got, rgb.size());
  auto px = [&](int x, int y, int c) { return int(rgb[(size_t(y) * W + size_t(x)) * 3 + size_t(c)]); };
  EXPECT_NEAR(px(10, 6, 0), 220, 25);
  EXPECT_NEAR(px(10, 6, 2), 20, 25);
  EXPECT_NEAR(px(10, 40, 0), 20, 25);
  EXPECT_NEAR(px(10, 40, 2), 220, 25);
}

TEST(VideoWriter, GifHasTheFramesWeWrote) {
  if (find_on_path("ffmpeg").empty() || find_on_path("ffprobe").empty()) GTEST_SKIP() << "ffmpeg absent";
  std::string path = out_dir() + "/ten.gif";
  std::filesystem::remove(path);
  write_frames(path, 64, 40, 10);
  EXPECT_EQ(ffprobe_frames(path), 10);
}

TEST(VideoWriter, MissingFfmpegAndBadExtensionAreClearErrors) {
  EXPECT_THROW(VideoWriter(out_dir() + "/x.avi", 16, 16, 10), std::runtime_error);
  const char* old = std::getenv("PATH");
  std::string saved = old ? old : "";
  setenv("PATH", "/nonexistent", 1);
  try {
    VideoWriter v(out_dir() + "/x.mp4", 16, 16, 10);
    setenv("PATH", saved.c_str(), 1);
    FAIL() << "no error without ffmpeg";
  } catch (const std::runtime_error& e) {
    setenv("PATH", saved.c_str(), 1);
    EXPECT_NE(std::string(e.what()).find("ffmpeg not found on PATH"), std::string::npos) << e.what();
  }
}

TEST(VideoWriter, WrongFrameSizeIsRejected) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg absent";
  VideoWriter v(out_dir() + "/size.mp4", 32, 32, 10);
  EXPECT_THROW(v.add_frame(Image(16, 16)), std::runtime_error);
}

}  // namespace
}  // namespace skyisle::render
