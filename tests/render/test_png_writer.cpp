// tests/render/test_png_writer.cpp — PNG round trip through stb, atomic writes.
#include <gtest/gtest.h>

#include <filesystem>

#include "render/png_writer.h"

namespace skyisle::render {
namespace {

Image gradient(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.pixel(x, y);
      p[0] = uint8_t(x * 7), p[1] = uint8_t(y * 13), p[2] = uint8_t((x ^ y) * 3), p[3] = 255;
    }
  return img;
}

std::string out_dir() {
  std::string d = std::string(SKYISLE_TEST_OUTPUT) + "/png";
  std::filesystem::create_directories(d);
  return d;
}

TEST(PngWriter, RoundTripsPixelsExactly) {
  Image a = gradient(37, 21);
  std::string path = out_dir() + "/gradient.png";
  write_png(path, a);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  Image b = read_png(path);
  ASSERT_EQ(b.width, 37);
  ASSERT_EQ(b.height, 21);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(PngWriter, EveryFilterAndLevelRoundTripsAndIsRepeatable) {
  Image a = gradient(53, 31);
  for (PngFilter f : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Paeth, PngFilter::Adaptive})
    for (int level : {0, 1, 6, 9})
      for (bool rle : {false, true}) {
        PngOptions o;
        o.filter = f, o.zlib_level = level, o.rle = rle;
        std::vector<unsigned char> bytes = encode_png(a, false, o), again;
        encode_png_into(a, again, o);
        EXPECT_EQ(bytes, again);
        std::string path = out_dir() + "/options.png";
        write_png_file(path, bytes);
        EXPECT_EQ(read_png(path).rgba, a.rgba) << int(f) << " " << level << " " << rle;
      }
  PngOptions bad;
  bad.zlib_level = 10;
  EXPECT_THROW(encode_png(a, false, bad), std::invalid_argument);
}

TEST(PngWriter, FlipsBottomUpRows) {
  Image a = gradient(8, 5);
  std::string path = out_dir() + "/flipped.png";
  write_png(path, a, /*flip_rows=*/true);
  Image b = read_png(path);
  for (int x = 0; x < 8; ++x) EXPECT_EQ(b.pixel(x, 0)[1], a.pixel(x, 4)[1]);
}

TEST(PngWriter, UnwritablePathGivesAClearErrorAndNoFile) {
  std::string path = out_dir() + "/no_such_dir/frame.png";
  try {
    write_png(path, gradient(4, 4));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(read_png(path), std::runtime_error);
}

}  // namespace
}  // namespace skyisle::render
