// render/png_writer.h — PNG files through stb_image_write (SPEC 6). Frames are
// already top row first (OsmesaContext sets OSMESA_Y_UP = 0), so no flip is
// needed; `flip_rows` is there for bottom-up buffers such as glReadPixels output.
#pragma once
#include <string>
#include <vector>

#include "render/image.h"

namespace skyisle::render {

// Encodes RGB (alpha dropped: frames are opaque) in memory.
std::vector<unsigned char> encode_png(const Image& img, bool flip_rows = false);
// Atomic: writes PATH.tmp then renames, so a failure never leaves a half-written
// PNG. Throws std::runtime_error naming the path and the OS reason.
void write_png(const std::string& path, const Image& img, bool flip_rows = false);
// Reads any PNG as RGBA (tests, image comparison). Throws naming the path.
Image read_png(const std::string& path);

}  // namespace skyisle::render
