// render/camera.cpp — aspect-preserving fit and the CLI parsers for sizes/regions.
#include "render/camera.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace skyisle::render {

Camera Camera::fit_region(Region region, int width, int height, float top_px, float margin_px) {
  if (!(region.w > 0 && region.h > 0) || !std::isfinite(region.w) || !std::isfinite(region.h))
    throw std::invalid_argument("camera region must have positive width and height");
  if (width <= 0 || height <= 0) throw std::invalid_argument("camera output size must be positive");
  Camera c;
  c.region_ = region;
  c.width_ = width;
  c.height_ = height;
  double avail_w = std::max(1.0, double(width) - 2.0 * margin_px);
  double avail_h = std::max(1.0, double(height) - top_px - 2.0 * margin_px);
  c.scale_ = std::min(avail_w / region.w, avail_h / region.h);
  // Centre the fitted rectangle in the area left below the HUD strip.
  c.offset_x_ = (double(width) - region.w * c.scale_) * 0.5;
  c.offset_y_ = top_px + (double(height) - top_px - region.h * c.scale_) * 0.5;
  return c;
}

Camera Camera::fit_map(sim::Vec2 map_size, int width, int height, float top_px, float margin_px) {
  return fit_region({0, 0, map_size.x, map_size.y}, width, height, top_px, margin_px);
}

namespace {
bool parse_number(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}
}  // namespace

Region parse_region(const std::string& text, const std::string& what) {
  std::vector<double> v;
  size_t start = 0;
  while (true) {
    size_t comma = text.find(',', start);
    std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double d;
    if (!parse_number(part, &d)) break;
    v.push_back(d);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 4 || !(v[2] > 0) || !(v[3] > 0))
    throw std::invalid_argument(what + ": expected X,Y,W,H in map units with W,H > 0, like 300,150,200,200, got '" +
                                text + "'");
  return {v[0], v[1], v[2], v[3]};
}

void parse_size(const std::string& text, const std::string& what, int* width, int* height) {
  auto fail = [&]() {
    return std::invalid_argument(what + ": expected WxH like 1280x720, got '" + text + "'");
  };
  size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) throw fail();
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 5 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  std::string ws = text.substr(0, x), hs = text.substr(x + 1);
  if (!digits(ws) || !digits(hs)) throw fail();
  int w = std::atoi(ws.c_str()), h = std::atoi(hs.c_str());
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    throw std::invalid_argument(what + ": width and height must be 16..8192, got '" + text + "'");
  *width = w;
  *height = h;
}

}  // namespace skyisle::render
