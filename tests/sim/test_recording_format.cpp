// tests/sim/test_recording_format.cpp — the binary layer under `.skyrep` (sim/recording/recording.h):
// CRC-32, little-endian field coding, and the reader's framing checks (magic,
// version, truncation, checksum, absurd lengths) on hand-built byte streams, so
// they hold independently of the arena.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "sim/io/binary_io.h"
#include "sim/io/crc32.h"
#include "sim/recording/recording.h"

namespace skyisle::sim {
namespace {

TEST(Crc32, KnownVectors) {
  const char* check = "123456789";
  EXPECT_EQ(crc32(check, 9), 0xCBF43926u);  // the standard CRC-32 check value
  EXPECT_EQ(crc32("", 0), 0u);
  const char* fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32(fox, std::strlen(fox)), 0x414FA339u);
}

TEST(Crc32, IncrementalEqualsOneShot) {
  const char* fox = "The quick brown fox jumps over the lazy dog";
  const size_t n = std::strlen(fox);
  for (size_t cut = 0; cut <= n; ++cut)
    EXPECT_EQ(crc32_update(crc32(fox, cut), fox + cut, n - cut), 0x414FA339u) << cut;
}

TEST(BinaryIo, LittleEndianLayout) {
  std::vector<unsigned char> b;
  ByteWriter w(b);
  w.u32(0x01020304u);
  w.i16(-2);
  w.f32(1.0f);
  w.u64(0x1122334455667788ull);
  ASSERT_EQ(b.size(), 4u + 2u + 4u + 8u);
  EXPECT_EQ(b[0], 0x04); EXPECT_EQ(b[1], 0x03); EXPECT_EQ(b[2], 0x02); EXPECT_EQ(b[3], 0x01);
  EXPECT_EQ(b[4], 0xFE); EXPECT_EQ(b[5], 0xFF);
  // 1.0f = 0x3F800000
  EXPECT_EQ(b[6], 0x00); EXPECT_EQ(b[7], 0x00); EXPECT_EQ(b[8], 0x80); EXPECT_EQ(b[9], 0x3F);
  EXPECT_EQ(b[10], 0x88); EXPECT_EQ(b[17], 0x11);

  ByteReader r(b.data(), 0, b.size());
  EXPECT_EQ(r.u32(), 0x01020304u);
  EXPECT_EQ(r.i16(), -2);
  EXPECT_EQ(r.f32(), 1.0f);
  EXPECT_EQ(r.u64(), 0x1122334455667788ull);
  EXPECT_TRUE(r.at_end());
}

TEST(BinaryIo, FloatBitsSurvive) {
  std::vector<unsigned char> b;
  ByteWriter w(b);
  w.f32(-0.0f);
  w.f32(1e-42f);  // subnormal
  ByteReader r(b.data(), 0, b.size());
  float z = r.f32(), s = r.f32();
  EXPECT_TRUE(std::signbit(z));
  EXPECT_EQ(z, 0.0f);
  EXPECT_EQ(s, 1e-42f);
}

TEST(BinaryIo, ReaderRefusesToPassItsEnd) {
  std::vector<unsigned char> b = {1, 2, 3, 4, 5, 6};
  ByteReader r(b.data(), 2, 5);  // bytes 2..4
  EXPECT_EQ(r.u16(), 0x0403);
  try {
    r.u32();
    FAIL() << "read past the end";
  } catch (const ByteUnderflow& u) {
    EXPECT_EQ(u.offset, 4u);
    EXPECT_EQ(u.wanted, 4u);
  }
  EXPECT_EQ(r.u8(), 5);
  EXPECT_THROW(r.u8(), ByteUnderflow);
}

// A syntactically framed file: magic, version, header JSON, `frames` frame records
// of `payload` bytes each, and a trailer with a correct CRC. Its contents are not
// a valid episode, so reading it must fail in the content pass, after framing and
// checksum passed.
std::vector<unsigned char> framed_file(int frames, size_t payload, bool with_trailer = true,
                                       const std::string& header = "{}") {
  std::vector<unsigned char> b;
  ByteWriter w(b);
  const unsigned char magic[8] = {'S', 'K', 'Y', 'R', 'E', 'P', 0, 1};
  w.bytes(magic, 8);
  w.u32(1);
  w.u32(uint32_t(header.size()));
  w.bytes(header.data(), header.size());
  for (int f = 0; f < frames; ++f) {
    w.u8('F');
    w.u32(uint32_t(payload));
    for (size_t i = 0; i < payload; ++i) w.u8(uint8_t(f * 31 + int(i)));
  }
  if (with_trailer) {
    const std::string m = "{}";
    w.u8('E');
    w.u32(uint32_t(4 + m.size() + 1 + 1 + 4 + 4));
    w.u32(uint32_t(m.size()));
    w.bytes(m.data(), m.size());
    w.u8(0);
    w.u8(1);
    w.u32(uint32_t(frames));
    w.u32(crc32(b.data(), b.size()));
  }
  return b;
}

std::string parse_error(const std::vector<unsigned char>& bytes) {
  try {
    parse_recording(bytes, "t.skyrep");
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "";
}

void set_u32(std::vector<unsigned char>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}
void fix_crc(std::vector<unsigned char>& b) { set_u32(b, b.size() - 4, crc32(b.data(), b.size() - 4)); }

TEST(RecordingFraming, WellFramedFileReachesTheContentChecks) {
  const auto b = framed_file(5, 40);
  const std::string e = parse_error(b);
  // Framing and CRC are fine, so the first complaint is the empty header object.
  EXPECT_NE(e.find("header.format: missing"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("t.skyrep: ", 0), 0u) << e;
}

// Absurdly nested header or trailer JSON is refused by a pre-scan, before the
// recursive parser sees it; a string full of brackets is not nesting.
TEST(RecordingFraming, DeeplyNestedJsonIsRefusedBeforeParsing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string e = parse_error(framed_file(2, 8, true, deep));
  EXPECT_NE(e.find("header JSON is nested deeper than 40 levels"), std::string::npos) << e;
  e = parse_error(framed_file(2, 8, true, "{\"x\": \"" + std::string(500, '[') + "\"}"));
  EXPECT_EQ(e.find("nested deeper"), std::string::npos) << e;
  EXPECT_NE(e.find("header.format: missing"), std::string::npos) << e;
}

TEST(RecordingFraming, EveryTruncationIsReported) {
  const auto b = framed_file(6, 37);
  ASSERT_EQ(b.size(), 16u + 2u + 6u * (5u + 37u) + 5u + 16u);
  for (size_t cut = 1; cut < b.size(); ++cut) {
    std::vector<unsigned char> t(b.begin(), b.begin() + long(cut));
    const std::string e = parse_error(t);
    EXPECT_NE(e.find("truncated at byte"), std::string::npos) << "cut " << cut << ": " << e;
  }
  EXPECT_EQ(parse_error({}), "t.skyrep: empty file, not a skyisle replay");
}

TEST(RecordingFraming, TruncationMessageNamesByteAndFrame) {
  auto b = framed_file(6, 37);
  // Cut in the middle of frame 3 (0-based): header 18 bytes + 3 whole records + 10.
  const size_t cut = 18 + 3 * 42 + 10;
  b.resize(cut);
  EXPECT_EQ(parse_error(b), "t.skyrep: truncated at byte " + std::to_string(cut) +
                                " (frame 3 of ?): file ends inside a frame record (it declares "
                                "37 bytes, 5 remain)");
  // Cut exactly after frame 3: no trailer.
  b.resize(18 + 4 * 42);
  EXPECT_NE(parse_error(b).find("after 4 frames without a trailer record"), std::string::npos);
}

TEST(RecordingFraming, FlippedByteIsAChecksumMismatch) {
  auto b = framed_file(6, 37);
  const uint32_t good = crc32(b.data(), b.size() - 4);
  b[18 + 2 * 42 + 5 + 11] ^= 0x10;  // inside frame 2's payload
  const uint32_t bad = crc32(b.data(), b.size() - 4);
  char expect[96];
  std::snprintf(expect, sizeof expect, "t.skyrep: checksum mismatch (stored 0x%08x, computed 0x%08x)",
                good, bad);
  EXPECT_EQ(parse_error(b), expect);
}

TEST(RecordingFraming, AnyFlippedByteIsAnError) {
  const auto good = framed_file(4, 23);
  for (size_t i = 0; i < good.size(); ++i) {
    for (unsigned char bit : {0x01, 0x80}) {
      auto b = good;
      b[i] ^= bit;
      EXPECT_NE(parse_error(b), "") << "byte " << i;
    }
  }
}

TEST(RecordingFraming, BadMagicAndVersion) {
  auto b = framed_file(2, 10);
  auto m = b;
  m[0] = 'X';
  EXPECT_EQ(parse_error(m), "t.skyrep: not a skyisle replay (bad magic)");
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G'};
  EXPECT_EQ(parse_error(png), "t.skyrep: not a skyisle replay (bad magic)");
  auto v = b;
  set_u32(v, 8, 7);
  EXPECT_EQ(parse_error(v), "t.skyrep: unsupported format version 7 (this build reads 1)");
}

TEST(RecordingFraming, HugeLengthsAreErrorsNotAllocations) {
  auto h = framed_file(2, 10);
  set_u32(h, 12, 0xFFFFFFFFu);  // header length
  EXPECT_NE(parse_error(h).find("declares 4294967295 bytes"), std::string::npos) << parse_error(h);
  auto f = framed_file(2, 10);
  set_u32(f, 18 + 1, 0xFFFFFFF0u);  // first frame's payload length
  EXPECT_NE(parse_error(f).find("file ends inside a frame record (it declares 4294967280 bytes"),
            std::string::npos)
      << parse_error(f);
  auto t = framed_file(2, 10);
  t[18] = 'Q';
  EXPECT_NE(parse_error(t).find("corrupted at byte 18: unknown record tag 0x51"), std::string::npos)
      << parse_error(t);
}

TEST(RecordingFraming, GarbageAfterTrailerAndFrameCount) {
  auto b = framed_file(2, 10);
  b.push_back(0);
  EXPECT_NE(parse_error(b).find("1 bytes after the trailer record"), std::string::npos);
  auto z = framed_file(0, 10);
  EXPECT_NE(parse_error(z).find("no frame records"), std::string::npos) << parse_error(z);
  // A correct CRC does not excuse a trailer that is too short for its fields.
  auto s = framed_file(1, 10, false);
  ByteWriter w(s);
  w.u8('E');
  w.u32(4);
  w.u32(crc32(s.data(), s.size()));
  EXPECT_NE(parse_error(s).find("shorter than its fixed fields"), std::string::npos) << parse_error(s);
  fix_crc(s);  // still rejected for the same reason
  EXPECT_NE(parse_error(s).find("shorter than its fixed fields"), std::string::npos);
}

}  // namespace
}  // namespace skyisle::sim
