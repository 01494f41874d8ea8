// render/image.h — an 8-bit RGBA image, top row first (the renderer sets
// OSMESA_Y_UP to 0 so the GL frame arrives in this order without a flip).
#pragma once
#include <cstdint>
#include <vector>

namespace skyisle::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0) {}
  uint8_t* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
  const uint8_t* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

}  // namespace skyisle::render
