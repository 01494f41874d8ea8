// render/png_writer.cpp
// Static implementations: no clash with other copies in the executable.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb_image.h>
#pragma GCC diagnostic pop

#include "render/png_writer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace skyisle::render {

namespace {
void append_bytes(void* ctx, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(ctx);
  auto* p = static_cast<unsigned char*>(data);
  out->insert(out->end(), p, p + size);
}
}  // namespace

std::vector<unsigned char> encode_png(const Image& img, bool flip_rows) {
  if (img.width <= 0 || img.height <= 0 || img.rgba.size() != size_t(img.width) * size_t(img.height) * 4)
    throw std::invalid_argument("encode_png: image has no pixels or a wrong buffer size");
  std::vector<unsigned char> rgb(size_t(img.width) * size_t(img.height) * 3);
  for (int y = 0; y < img.height; ++y) {
    const uint8_t* src = img.pixel(0, flip_rows ? img.height - 1 - y : y);
    unsigned char* dst = &rgb[size_t(y) * size_t(img.width) * 3];
    for (int x = 0; x < img.width; ++x) {
      dst[x * 3] = src[x * 4];
      dst[x * 3 + 1] = src[x * 4 + 1];
      dst[x * 3 + 2] = src[x * 4 + 2];
    }
  }
  std::vector<unsigned char> png;
  png.reserve(rgb.size() / 4);
  if (!stbi_write_png_to_func(append_bytes, &png, img.width, img.height, 3, rgb.data(), img.width * 3))
    throw std::runtime_error("encode_png: stb_image_write failed");
  return png;
}

namespace {
// Built by appending: GCC 12 raises a false -Wrestrict on chained
// `std::string + const char*` here (GCC bug 105329).
std::runtime_error png_error(const std::string& path, const char* what, const char* why) {
  std::string msg = path;
  msg += ": ";
  msg += what;
  msg += ": ";
  msg += why;
  return std::runtime_error(msg);
}
}  // namespace

void write_png(const std::string& path, const Image& img, bool flip_rows) {
  std::vector<unsigned char> png = encode_png(img, flip_rows);
  std::string tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw png_error(path, "cannot write PNG", std::strerror(errno));
  bool ok = std::fwrite(png.data(), 1, png.size(), f) == png.size();
  int err = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw png_error(path, "cannot write PNG", std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    std::remove(tmp.c_str());
    throw png_error(path, "cannot rename PNG into place", std::strerror(err));
  }
}

Image read_png(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (!data) throw png_error(path, "cannot read PNG", stbi_failure_reason());
  Image img(w, h);
  std::memcpy(img.rgba.data(), data, img.rgba.size());
  stbi_image_free(data);
  return img;
}

}  // namespace skyisle::render
