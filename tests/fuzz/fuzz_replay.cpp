// tests/fuzz/fuzz_replay.cpp — libFuzzer harness for the .skyrep reader
// (sim/recording/recording.cpp): any bytes parse or throw RecordingError, never a crash or a
// sanitizer report.
#include <cstddef>
#include <cstdint>
#include <span>

#include "sim/recording/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const skyisle::sim::Recording r =
        skyisle::sim::parse_recording(std::span<const unsigned char>(data, size), "fuzz.skyrep");
    (void)r;
  } catch (const skyisle::sim::RecordingError&) {
  }
  return 0;
}
