// Tests for rl/float16: exact values, documented error bound, specials.
#include "rl/float16.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace skyisle::rl {
namespace {

TEST(Float16, ExactValuesAndBitPatterns) {
  EXPECT_EQ(float_to_half(1.0f), 0x3c00);
  EXPECT_EQ(float_to_half(-2.0f), 0xc000);
  EXPECT_EQ(float_to_half(65504.0f), 0x7bff);
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(half_to_float(0x3555), 0.333251953125f);
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3c00);  // tie -> even
  EXPECT_EQ(float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);
}

TEST(Float16, SpecialsAndOverflow) {
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(float_to_half(1e6f), 0x7c00);
  EXPECT_EQ(float_to_half(65519.0f), 0x7bff);
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);
  EXPECT_TRUE(std::isnan(half_to_float(float_to_half(std::nanf("")))));
  EXPECT_TRUE(std::isinf(half_to_float(0xfc00)));
}

TEST(Float16, EveryHalfRoundTripsExactly) {
  for (uint32_t h = 0; h < 0x10000; ++h) {
    const float f = half_to_float(uint16_t(h));
    if (std::isnan(f)) continue;
    ASSERT_EQ(float_to_half(f), h) << std::hex << h;
  }
}

TEST(Float16, ErrorBoundOnNormalisedRange) {
  // Documented: |x| <= 1 -> absolute error <= 2^-12; relative <= 2^-11 for normals.
  double worst_abs = 0, worst_rel = 0;
  for (int i = 0; i <= 2000000; ++i) {
    const float x = -1.0f + 2.0f * float(i) / 2000000.0f;
    const float y = half_to_float(float_to_half(x));
    const double e = std::fabs(double(y) - double(x));
    worst_abs = std::max(worst_abs, e);
    if (std::fabs(x) >= std::ldexp(1.0f, -14)) worst_rel = std::max(worst_rel, e / std::fabs(x));
  }
  EXPECT_LE(worst_abs, std::ldexp(1.0, -12));
  EXPECT_LE(worst_rel, std::ldexp(1.0, -11));
  EXPECT_GT(worst_abs, 0.0);
}

}  // namespace
}  // namespace skyisle::rl

namespace skyisle::rl {
namespace {

TEST(Float16, BulkConversionMatchesScalar) {
  // floats_to_halves/halves_to_floats may use F16C; they must agree bit for bit
  // with the scalar reference (determinism across builds).
  std::vector<uint16_t> all(0x10000);
  for (uint32_t h = 0; h < 0x10000; ++h) all[h] = uint16_t(h);
  std::vector<float> f(all.size());
  halves_to_floats(all.data(), all.size(), f.data());
  for (uint32_t h = 0; h < 0x10000; ++h) {
    const float s = half_to_float(uint16_t(h));
    if (std::isnan(s)) {
      ASSERT_TRUE(std::isnan(f[h]));
      continue;
    }
    ASSERT_EQ(f[h], s) << std::hex << h;
  }
  std::vector<float> x(1000003);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::ldexp(float(i) - 500000.0f, -10) * 1.0001f;
  x[0] = 1e-7f;
  x[1] = 70000.0f;
  x[2] = -3e-6f;
  std::vector<uint16_t> h(x.size());
  floats_to_halves(x.data(), x.size(), h.data());
  for (size_t i = 0; i < x.size(); ++i) ASSERT_EQ(h[i], float_to_half(x[i])) << x[i];
}

}  // namespace
}  // namespace skyisle::rl
