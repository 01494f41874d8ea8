// sim/world/random.h — the per-environment random number generator.
// Every Arena, policy and trainer owns one of these; there is no global RNG
// (shared RNG state would make one run's numbers depend on what else ran). PCG32 (O'Neill 2014):
// small state, fast, bit-identical across compilers, serialisable as two words.
#pragma once
#include <cmath>
#include <cstdint>

namespace skyisle::sim {

class Rng {
 public:
  Rng() { seed(0); }
  explicit Rng(uint64_t s, uint64_t stream = 0x5851f42d4c957f2dULL) { seed(s, stream); }

  void seed(uint64_t s, uint64_t stream = 0x5851f42d4c957f2dULL) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += s;
    next_u32();
  }

  uint32_t next_u32() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
  }
  uint64_t next_u64() { return (uint64_t(next_u32()) << 32) | next_u32(); }

  // Uniform in [0, 1) with 24 bits (float) / 53 bits (double).
  float uniform() { return float(next_u32() >> 8) * (1.0f / 16777216.0f); }
  double uniform_double() { return double(next_u64() >> 11) * (1.0 / 9007199254740992.0); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n) (Lemire's nearly-divisionless method is overkill here).
  uint32_t below(uint32_t n) { return n == 0 ? 0 : uint32_t((uint64_t(next_u32()) * n) >> 32); }
  // Standard normal by Box-Muller; no cached spare so the state stays two words.
  float normal() {
    float u1 = uniform();
    float u2 = uniform();
    if (u1 < 1e-12f) u1 = 1e-12f;
    return std::sqrt(-2.0f * std::log(u1)) * std::cos(6.28318530718f * u2);
  }

  uint64_t state() const { return state_; }
  uint64_t increment() const { return inc_; }
  void set_raw(uint64_t state, uint64_t inc) { state_ = state; inc_ = inc; }

 private:
  uint64_t state_ = 0;
  uint64_t inc_ = 1;
};

// splitmix64: derive independent seeds (env k of a vector, episode e) from one seed.
inline uint64_t mix_seed(uint64_t a, uint64_t b) {
  uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace skyisle::sim
