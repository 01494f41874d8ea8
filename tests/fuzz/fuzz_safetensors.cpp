// tests/fuzz/fuzz_safetensors.cpp — libFuzzer harness for the safetensors reader
// (rl/safetensors.cpp): any bytes parse or throw SafetensorsError; every tensor of
// a file that parses can be read back at its own dtype and shape.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rl/safetensors.h"

using skyisle::rl::SafetensorsError;
using skyisle::rl::SafetensorsFile;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const SafetensorsFile f = SafetensorsFile::parse(std::vector<uint8_t>(data, data + size), "fuzz.safetensors");
    for (const std::string& name : f.names()) {
      const auto& info = f.info(name);
      const auto bytes = f.bytes(name);
      if (bytes.size() > (1u << 20)) continue;
      std::vector<uint8_t> out(bytes.size());
      f.read_into(name, info.dtype, info.shape, out.data(), out.size());
    }
    for (const auto& [k, v] : f.metadata()) (void)f.metadata_value(k);
  } catch (const SafetensorsError&) {
  }
  return 0;
}
