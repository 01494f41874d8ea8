// tests/render/test_image_compare.cpp — thresholds, fractions and the diff image.
#include <gtest/gtest.h>

#include "render/image_compare.h"

namespace skyisle::render {
namespace {

Image flat(int w, int h, uint8_t v) {
  Image img(w, h);
  for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = (i % 4 == 3) ? 255 : v;
  return img;
}

TEST(ImageCompare, IdenticalImagesMatch) {
  CompareResult r = compare_images(flat(10, 10, 90), flat(10, 10, 90));
  EXPECT_TRUE(r.match);
  EXPECT_EQ(r.differing, 0);
  EXPECT_EQ(r.max_delta, 0);
}

TEST(ImageCompare, ChannelThresholdAndFractionDecide) {
  Image a = flat(10, 10, 100), b = flat(10, 10, 100);
  b.pixel(3, 4)[1] = 110;  // within threshold 16
  b.pixel(5, 5)[2] = 200;  // over
  b.pixel(6, 5)[0] = 0;    // over
  CompareOptions opt;
  opt.channel_threshold = 16;
  opt.max_fraction = 0.02;
  CompareResult r = compare_images(a, b, opt);
  EXPECT_EQ(r.differing, 2);
  EXPECT_DOUBLE_EQ(r.fraction, 0.02);
  EXPECT_EQ(r.max_delta, 100);
  EXPECT_TRUE(r.match);
  opt.max_fraction = 0.019;
  EXPECT_FALSE(compare_images(a, b, opt).match);
  // Diff image: differing pixels magenta, others the expected at a third.
  EXPECT_EQ(r.diff.pixel(5, 5)[0], 255);
  EXPECT_EQ(r.diff.pixel(5, 5)[1], 0);
  EXPECT_EQ(r.diff.pixel(5, 5)[2], 255);
  EXPECT_EQ(r.diff.pixel(0, 0)[0], 33);
  EXPECT_NE(r.summary().find("2 of 100 pixels"), std::string::npos) << r.summary();
}

TEST(ImageCompare, ADeltaOfExactlyTheThresholdIsWithinIt) {
  // "differs by more than channel_threshold" (image_compare.h): the threshold
  // itself is still a match, one more is not, in any of R, G, B; alpha never counts.
  for (int channel = 0; channel < 3; ++channel) {
    Image a = flat(4, 4, 100), b = flat(4, 4, 100);
    CompareOptions opt;
    opt.channel_threshold = 16;
    b.pixel(1, 1)[channel] = 116;
    b.pixel(2, 2)[channel] = 84;
    EXPECT_EQ(compare_images(a, b, opt).differing, 0) << "channel " << channel;
    b.pixel(1, 1)[channel] = 117;
    EXPECT_EQ(compare_images(a, b, opt).differing, 1) << "channel " << channel;
  }
  Image a = flat(4, 4, 100), b = flat(4, 4, 100);
  b.pixel(0, 0)[3] = 0;
  EXPECT_EQ(compare_images(a, b, CompareOptions{}).differing, 0);
}

TEST(ImageCompare, DifferentSizesNeverMatch) {
  CompareResult r = compare_images(flat(10, 10, 0), flat(10, 11, 0));
  EXPECT_FALSE(r.match);
  EXPECT_FALSE(r.same_size);
}

}  // namespace
}  // namespace skyisle::render
