// sim/io/crc32.h — CRC-32 (IEEE 802.3 / zlib polynomial, reflected 0xEDB88320),
// the checksum of the `.skyrep` trailer (sim/recording/recording.h). Incremental so the recorder can
// checksum its stream as it writes it; crc32("123456789") == 0xCBF43926.
#pragma once
#include <cstddef>
#include <cstdint>

namespace skyisle::sim {

// Continues a running CRC: crc32_update(crc32_update(0, a), b) == crc32(a ++ b).
uint32_t crc32_update(uint32_t crc, const void* data, size_t n);
inline uint32_t crc32(const void* data, size_t n) { return crc32_update(0, data, n); }

}  // namespace skyisle::sim
