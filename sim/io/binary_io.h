// sim/io/binary_io.h — explicit little-endian (de)serialisation for binary files
// (the `.skyrep` replay, sim/recording/recording.h). Every field is written byte by byte, never by
// memcpy of a struct, so padding and host byte order never reach a file and a
// file written on one machine reads identically on another.
#pragma once
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace skyisle::sim {

// Appends fields to a byte buffer owned by the caller (reserved once, reused).
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<unsigned char>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void i8(int8_t v) { u8(static_cast<uint8_t>(v)); }
  void u16(uint16_t v) {
    u8(uint8_t(v));
    u8(uint8_t(v >> 8));
  }
  void i16(int16_t v) { u16(static_cast<uint16_t>(v)); }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(uint8_t(v >> (8 * i)));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(uint8_t(v >> (8 * i)));
  }
  // IEEE-754 bit pattern, so NaN payloads and -0 survive a round trip.
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  // Overwrites 4 bytes at `at` (record lengths known only after the payload).
  void patch_u32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) out_[at + size_t(i)] = uint8_t(v >> (8 * i));
  }
  size_t size() const { return out_.size(); }

 private:
  std::vector<unsigned char>& out_;
};

// Thrown by ByteReader when a read would pass the end of its range; the caller
// knows the file and record and turns it into a message.
struct ByteUnderflow {
  size_t offset;   // absolute offset of the failed read
  size_t wanted;   // bytes it needed
};

// Bounds-checked cursor over [begin, end) of a buffer; offsets are absolute.
class ByteReader {
 public:
  ByteReader(const unsigned char* data, size_t begin, size_t end)
      : data_(data), pos_(begin), end_(end) {}
  size_t pos() const { return pos_; }
  size_t remaining() const { return end_ - pos_; }
  bool at_end() const { return pos_ == end_; }

  void need(size_t n) const {
    if (n > end_ - pos_) throw ByteUnderflow{pos_, n};
  }
  uint8_t u8() {
    need(1);
    return data_[pos_++];
  }
  int8_t i8() { return static_cast<int8_t>(u8()); }
  uint16_t u16() {
    need(2);
    uint16_t v = uint16_t(data_[pos_] | (data_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  int16_t i16() { return static_cast<int16_t>(u16()); }
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(data_[pos_ + size_t(i)]) << (8 * i);
    pos_ += 4;
    return v;
  }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  uint64_t u64() {
    need(8);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(data_[pos_ + size_t(i)]) << (8 * i);
    pos_ += 8;
    return v;
  }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string_view view(size_t n) {
    need(n);
    std::string_view v(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return v;
  }
  void skip(size_t n) {
    need(n);
    pos_ += n;
  }

 private:
  const unsigned char* data_;
  size_t pos_, end_;
};

}  // namespace skyisle::sim
