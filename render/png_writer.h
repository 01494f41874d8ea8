// render/png_writer.h — PNG files through libpng and zlib (read back through
// stb_image). Frames are already top row first (OsmesaContext sets OSMESA_Y_UP =
// 0), so no flip is needed; `flip_rows` is there for bottom-up buffers such as
// glReadPixels output. The bytes depend only on the pixels and the options, so
// the same frame always gives the same file.
#pragma once
#include <string>
#include <vector>

#include "render/image.h"

namespace skyisle::render {

// PNG row filters (PNG specification, section 6) as libpng applies them;
// Adaptive lets libpng pick one per row (smaller, slower).
enum class PngFilter { None, Sub, Up, Paeth, Adaptive };

struct PngOptions {
  int zlib_level = 6;                    // 0 (store) .. 9 (smallest)
  PngFilter filter = PngFilter::Adaptive;
  bool rle = false;                      // zlib's Z_RLE strategy (fast on flat colour areas)
  // stb_image_write's own deflate instead of libpng (the encoder `render` used
  // first; `bench render --replay --baseline` measures it). Level and filter
  // are then stb's: level 8, best filter per row.
  bool stb = false;
  // The replay renderer's frame settings: several times faster than the
  // defaults, files somewhat larger (measured by `skyisle bench render --replay`).
  static PngOptions fast();
  static PngOptions stb_baseline();
};

// Encodes RGB (alpha dropped: frames are opaque) in memory.
std::vector<unsigned char> encode_png(const Image& img, bool flip_rows = false,
                                      const PngOptions& options = PngOptions{});
// Same, into `out` (cleared first, capacity kept: no allocation once warm).
void encode_png_into(const Image& img, std::vector<unsigned char>& out, const PngOptions& options,
                     bool flip_rows = false);
// Atomic: writes PATH.tmp then renames, so a failure never leaves a half-written
// PNG. Throws std::runtime_error naming the path and the OS reason.
void write_png(const std::string& path, const Image& img, bool flip_rows = false);
// The atomic write of already-encoded bytes (PATH.tmp, then rename; not
// fsync'ed: frames are cheap to make again). Throws std::runtime_error naming the path.
void write_png_file(const std::string& path, const std::vector<unsigned char>& bytes);
// Reads any PNG as RGBA (tests, image comparison). Throws naming the path.
Image read_png(const std::string& path);

}  // namespace skyisle::render
