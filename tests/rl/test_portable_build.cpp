// tests/rl/test_portable_build.cpp — the portable (no AVX2/FMA/F16C) build of
// rl/'s numerical core: compiled into rl_portable_tests together with the core's
// own tests, so the fallback a CPU without AVX2 gets is built and tested here.
#include <gtest/gtest.h>

#include <vector>

#include "rl/float16.h"

namespace {

TEST(PortableBuild, CompiledWithoutAvx2FmaF16c) {
#if defined(__AVX2__) || defined(__FMA__) || defined(__F16C__)
  FAIL() << "rl_portable_tests was compiled with SIMD flags; the fallback is not what runs";
#else
  SUCCEED();
#endif
}

TEST(PortableBuild, ScalarHalfConversionRoundTrips) {
  std::vector<float> in = {0.f, 1.f, -2.5f, 0.333333f, 65504.f, 1e-6f, -0.f, 7.f, 1000.f};
  std::vector<uint16_t> h(in.size());
  std::vector<float> back(in.size());
  skyisle::rl::floats_to_halves(in.data(), in.size(), h.data());
  skyisle::rl::halves_to_floats(h.data(), h.size(), back.data());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(h[i], skyisle::rl::float_to_half(in[i])) << i;
    EXPECT_NEAR(back[i], in[i], 4.9e-4 * std::abs(in[i]) + 3e-8) << i;
  }
}

}  // namespace
