// tests/fuzz/fuzz_replay.cpp — libFuzzer harness for the .skyrep reader
// (sim/replay.cpp): any bytes parse or throw ReplayError, never a crash or a
// sanitizer report.
#include <cstddef>
#include <cstdint>
#include <span>

#include "sim/replay.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const skyisle::sim::Replay r =
        skyisle::sim::parse_replay(std::span<const unsigned char>(data, size), "fuzz.skyrep");
    (void)r;
  } catch (const skyisle::sim::ReplayError&) {
  }
  return 0;
}
