// tests/render/test_camera.cpp — aspect-preserving fit, zoom and the CLI parsers.
#include <gtest/gtest.h>

#include <string>

#include "render/camera.h"

namespace skyisle::render {
namespace {

TEST(Camera, FitsTheWholeMapPreservingAspectAndCentres) {
  // 800x500 map into 1280x720 with a 30 px HUD strip and 8 px margins:
  // scale = min(1264/800, 674/500) = 1.348.
  Camera c = Camera::fit_map({800, 500}, 1280, 720, 30, 8);
  EXPECT_NEAR(c.scale(), 1.348, 1e-9);
  PixelPoint tl = c.to_pixel({0, 500}), br = c.to_pixel({800, 0});
  EXPECT_NEAR(br.x - tl.x, 800 * 1.348, 1e-3);
  EXPECT_NEAR(br.y - tl.y, 500 * 1.348, 1e-3);
  EXPECT_NEAR(tl.x, (1280 - 800 * 1.348) / 2, 1e-3);  // centred horizontally
  EXPECT_NEAR(tl.y, 38.0, 1e-3);                       // HUD + margin
  // y up in the map is y down in pixels.
  EXPECT_LT(c.to_pixel({0, 400}).y, c.to_pixel({0, 100}).y);
}

TEST(Camera, RoundTripsAndZoomsIntoARegion) {
  Camera c = Camera::fit_region({300, 150, 200, 200}, 640, 400, 0, 0);
  EXPECT_NEAR(c.scale(), 2.0, 1e-12);  // min(640/200, 400/200)
  PixelPoint centre = c.to_pixel({400, 250});
  EXPECT_NEAR(centre.x, 320, 1e-4);
  EXPECT_NEAR(centre.y, 200, 1e-4);
  sim::Vec2 back = c.to_map(c.to_pixel({333.25, 177.5}));
  EXPECT_NEAR(back.x, 333.25, 1e-3);
  EXPECT_NEAR(back.y, 177.5, 1e-3);
  EXPECT_THROW(Camera::fit_region({0, 0, 0, 10}, 640, 400), std::invalid_argument);
}

TEST(Camera, ParsesSizesAndRejectsBadOnesWithTheOptionName) {
  int w = 0, h = 0;
  parse_size("1280x720", "--size", &w, &h);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 720);
  try {
    parse_size("12x", "--size", &w, &h);
    FAIL() << "12x accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--size: expected WxH like 1280x720, got '12x'");
  }
  for (const char* bad : {"", "x720", "1280*720", "-5x10", "1280x720x3", "8x8", "99999x10"})
    EXPECT_THROW(parse_size(bad, "--size", &w, &h), std::invalid_argument) << bad;
}

TEST(Camera, SizeLimitsAre16To8192OnBothSides) {
  int w = 0, h = 0;
  for (const char* ok : {"16x16", "8192x8192", "16x8192", "8192x16"}) {
    EXPECT_NO_THROW(parse_size(ok, "--size", &w, &h)) << ok;
  }
  parse_size("8192x16", "--size", &w, &h);
  EXPECT_EQ(w, 8192);
  EXPECT_EQ(h, 16);
  for (const char* bad : {"15x16", "16x15", "8193x16", "16x8193", "0x0"}) {
    try {
      parse_size(bad, "--size", &w, &h);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), std::string("--size: width and height must be 16..8192, got '") + bad + "'");
    }
  }
}

TEST(Camera, ParsesRegions) {
  Region r = parse_region("300,150.5,200,100", "--zoom");
  EXPECT_DOUBLE_EQ(r.x, 300);
  EXPECT_DOUBLE_EQ(r.y, 150.5);
  EXPECT_DOUBLE_EQ(r.w, 200);
  EXPECT_DOUBLE_EQ(r.h, 100);
  EXPECT_THROW(parse_region("1,2,3", "--zoom"), std::invalid_argument);
  EXPECT_THROW(parse_region("1,2,0,4", "--zoom"), std::invalid_argument);
  EXPECT_THROW(parse_region("a,b,c,d", "--zoom"), std::invalid_argument);
}

}  // namespace
}  // namespace skyisle::render
