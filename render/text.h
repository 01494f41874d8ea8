// render/text.h — text through stb_truetype with the embedded DejaVu Sans Mono
// (assets/fonts/, Bitstream Vera licence beside it), so frames never depend on
// the fonts installed on the machine. The atlas is baked once on the CPU; the
// GL pass uploads it as a single-channel texture with mipmaps.
#pragma once
#include <cstdint>
#include <string_view>
#include <vector>

#include "render/draw_list.h"

namespace skyisle::render {

class FontAtlas {
 public:
  static constexpr int kAtlasWidth = 512;
  static constexpr int kAtlasHeight = 256;
  static constexpr float kBakePixels = 32.0f;  // drawn smaller through mipmaps

  // Bakes printable ASCII (32..126) from the embedded font; throws on failure.
  FontAtlas();

  const std::vector<uint8_t>& pixels() const { return pixels_; }  // kAtlasWidth*kAtlasHeight, top row first
  // Width in pixels of `text` drawn at `pixel_height`.
  float measure(std::string_view text, float pixel_height) const;
  // Appends textured quads; (x, y_baseline) in pixels. Characters outside
  // 32..126 draw as '?'. Returns the advance width.
  float append(DrawList& list, float x, float y_baseline, std::string_view text,
               float pixel_height, Rgba color) const;
  // Distance from the baseline to the top of capitals at `pixel_height`.
  float ascent(float pixel_height) const { return ascent_ * pixel_height / kBakePixels; }

 private:
  struct Glyph {
    float x0, y0, x1, y1;  // atlas pixel rectangle
    float xoff, yoff, advance;
  };
  std::vector<uint8_t> pixels_;
  Glyph glyphs_[95];
  float ascent_ = 0;
};

}  // namespace skyisle::render
