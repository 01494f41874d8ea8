// render/png_writer.cpp — libpng's error handler longjmps, so the setjmp sits
// in a function without C++ objects (png_encode_rows).
#include <png.h>
#include <zlib.h>
// Static implementation: no clash with other copies in the executable.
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

#include "sim/io/atomic_file.h"

namespace skyisle::render {

PngOptions PngOptions::fast() {
  PngOptions o;
  o.zlib_level = 1;
  o.filter = PngFilter::Sub;
  o.rle = true;
  return o;
}

PngOptions PngOptions::stb_baseline() {
  PngOptions o;
  o.stb = true;
  o.zlib_level = 8;
  return o;
}

namespace {
void stb_append(void* ctx, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(ctx);
  auto* p = static_cast<unsigned char*>(data);
  out->insert(out->end(), p, p + size);
}

void encode_stb(const Image& img, std::vector<unsigned char>& out, bool flip_rows) {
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
  if (!stbi_write_png_to_func(stb_append, &out, img.width, img.height, 3, rgb.data(), img.width * 3))
    throw std::runtime_error("encode_png: stb_image_write failed");
}

void append_bytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}
void flush_nothing(png_structp) {}
void png_error_jump(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void png_warning_ignore(png_structp, png_const_charp) {}

int libpng_filter(PngFilter f) {
  switch (f) {
    case PngFilter::None: return PNG_FILTER_NONE;
    case PngFilter::Sub: return PNG_FILTER_SUB;
    case PngFilter::Up: return PNG_FILTER_UP;
    case PngFilter::Paeth: return PNG_FILTER_PAETH;
    case PngFilter::Adaptive: break;
  }
  return PNG_ALL_FILTERS;
}

// Returns false when libpng reported an error. Rows are RGBA; libpng drops the
// alpha byte (png_set_filler), so no RGB copy is made.
bool png_encode_rows(png_structp png, png_infop info, const Image& img, std::vector<unsigned char>* out,
                     const PngOptions& o, bool flip_rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, append_bytes, flush_nothing);
  png_set_compression_level(png, o.zlib_level);
  png_set_compression_strategy(png, o.rle ? Z_RLE : o.filter == PngFilter::None ? Z_DEFAULT_STRATEGY : Z_FILTERED);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, libpng_filter(o.filter));
  png_set_IHDR(png, info, png_uint_32(img.width), png_uint_32(img.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER);
  for (int y = 0; y < img.height; ++y)
    png_write_row(png, const_cast<png_bytep>(img.pixel(0, flip_rows ? img.height - 1 - y : y)));
  png_write_end(png, nullptr);
  return true;
}
}  // namespace

void encode_png_into(const Image& img, std::vector<unsigned char>& out, const PngOptions& options, bool flip_rows) {
  if (img.width <= 0 || img.height <= 0 || img.rgba.size() != size_t(img.width) * size_t(img.height) * 4)
    throw std::invalid_argument("encode_png: image has no pixels or a wrong buffer size");
  if (options.zlib_level < 0 || options.zlib_level > 9)
    throw std::invalid_argument("encode_png: zlib level must be 0..9");
  out.clear();
  if (options.stb) return encode_stb(img, out, flip_rows);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_jump, png_warning_ignore);
  if (!png) throw std::runtime_error("encode_png: libpng cannot start");
  png_infop info = png_create_info_struct(png);
  bool ok = info && png_encode_rows(png, info, img, &out, options, flip_rows);
  png_destroy_write_struct(&png, info ? &info : nullptr);
  if (!ok) throw std::runtime_error("encode_png: libpng failed");
}

std::vector<unsigned char> encode_png(const Image& img, bool flip_rows, const PngOptions& options) {
  std::vector<unsigned char> png;
  png.reserve(img.rgba.size() / 8);
  encode_png_into(img, png, options, flip_rows);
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
  write_png_file(path, encode_png(img, flip_rows));
}

void write_png_file(const std::string& path, const std::vector<unsigned char>& png) {
  // Frames are cheap to render again: renamed into place, not fsync'ed (sim/io/atomic_file.h).
  try {
    sim::write_file_atomic(path, png, sim::Sync::RenameOnly);
  } catch (const sim::FileError& e) {
    throw std::runtime_error(std::string(e.what()) + " (PNG)");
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
