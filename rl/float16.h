// rl/float16.h — IEEE 754 binary16 storage for replay observations.
// Why: 10 v 10 observations (~2000 floats per joint timestep) x 5e5 timesteps are
// 4 GB in float32, over a 2.5 GB peak-RSS budget; half precision is
// 2 GB. Hand-written, portable, bit-exact on every compiler (no F16C needed).
//
// Precision: round-to-nearest-even with 11 significant bits, so for normal
// values |decode(encode(x)) - x| <= 2^-11 |x| (relative 4.9e-4); for |x| <= 1
// (our normalised observations) the absolute error is <= 2^-12 = 2.44e-4.
// |x| < 2^-14 uses subnormals (absolute error <= 2^-25); |x| > 65504 -> +-inf;
// NaN stays NaN.
#pragma once
#include <cstddef>
#include <cstdint>

namespace skyisle::rl {

uint16_t float_to_half(float f);
float half_to_float(uint16_t h);
void floats_to_halves(const float* in, size_t n, uint16_t* out);
void halves_to_floats(const uint16_t* in, size_t n, float* out);

}  // namespace skyisle::rl
