// tests/render/test_video_writer.cpp — frames piped to ffmpeg; ffprobe counts them.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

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
