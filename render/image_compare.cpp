// render/image_compare.cpp
#include "render/image_compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace skyisle::render {

std::string CompareResult::summary() const {
  if (!same_size) return "image sizes differ";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%ld of %ld pixels (%.3f%%) differ, max channel delta %d", differing,
                long(diff.width) * diff.height, fraction * 100.0, max_delta);
  return buf;
}

CompareResult compare_images(const Image& a, const Image& e, const CompareOptions& opt) {
  CompareResult r;
  r.same_size = a.width == e.width && a.height == e.height && a.width > 0 && a.height > 0;
  if (!r.same_size) return r;
  r.diff = Image(a.width, a.height);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const uint8_t* p = a.pixel(x, y);
      const uint8_t* q = e.pixel(x, y);
      int d = std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2])});
      r.max_delta = std::max(r.max_delta, d);
      uint8_t* o = r.diff.pixel(x, y);
      if (d > opt.channel_threshold) {
        ++r.differing;
        o[0] = 255, o[1] = 0, o[2] = 255;
      } else {
        // Expected image at a third of its brightness, for context.
        o[0] = uint8_t(q[0] / 3), o[1] = uint8_t(q[1] / 3), o[2] = uint8_t(q[2] / 3);
      }
      o[3] = 255;
    }
  }
  r.fraction = double(r.differing) / (double(a.width) * double(a.height));
  r.match = r.fraction <= opt.max_fraction;
  return r;
}

}  // namespace skyisle::render
