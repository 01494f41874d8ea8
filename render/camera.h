// render/camera.h — maps map units (origin bottom-left, y up; README "Frame and
// units") to output pixels (origin top-left, y down). The view region is fitted
// into the map area of the frame (below the HUD strip) preserving aspect ratio,
// so islands are never stretched whatever the output size.
#pragma once
#include <string>

#include "sim/world/types.h"

namespace skyisle::render {

struct Region {
  double x = 0, y = 0, w = 0, h = 0;  // map units: lower-left corner and size
};

struct PixelPoint {
  float x = 0, y = 0;
};

class Camera {
 public:
  Camera() = default;
  // Whole map (`map_size`) fitted into a width x height frame whose top `top_px`
  // pixels are kept for the HUD, with `margin_px` around.
  static Camera fit_map(sim::Vec2 map_size, int width, int height, float top_px = 0,
                        float margin_px = 8);
  // A region of the map (zoom/pan) fitted likewise; throws std::invalid_argument
  // when the region has no area.
  static Camera fit_region(Region region, int width, int height, float top_px = 0,
                           float margin_px = 8);

  PixelPoint to_pixel(sim::Vec2 m) const {
    return {float(offset_x_ + (m.x - region_.x) * scale_),
            float(offset_y_ + (region_.y + region_.h - m.y) * scale_)};
  }
  sim::Vec2 to_map(PixelPoint p) const {
    return {region_.x + (p.x - offset_x_) / scale_, region_.y + region_.h - (p.y - offset_y_) / scale_};
  }
  double scale() const { return scale_; }  // pixels per map unit
  int width() const { return width_; }
  int height() const { return height_; }
  const Region& region() const { return region_; }

 private:
  Region region_;
  int width_ = 0, height_ = 0;
  double scale_ = 1, offset_x_ = 0, offset_y_ = 0;
};

// "X,Y,W,H" in map units; throws std::invalid_argument with a message naming
// `what` (e.g. "--zoom") on bad text.
Region parse_region(const std::string& text, const std::string& what);
// "WxH" like 1280x720 (each 16..8192); throws std::invalid_argument:
// "--size: expected WxH like 1280x720, got '12x'".
void parse_size(const std::string& text, const std::string& what, int* width, int* height);

}  // namespace skyisle::render
