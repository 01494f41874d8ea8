// render/text.cpp — stb_truetype baking and quad layout.
// Static implementation (no symbol clash with ImGui's copy); its unused
// functions would warn, and it is not our code.
#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_truetype.h>
#pragma GCC diagnostic pop

#include "render/text.h"

#include <cstddef>
#include <stdexcept>

namespace skyisle::render {
namespace assets {
extern const unsigned char font_ttf[];
extern const std::size_t font_ttf_size;
}  // namespace assets

FontAtlas::FontAtlas() : pixels_(size_t(kAtlasWidth) * kAtlasHeight, 0) {
  stbtt_bakedchar baked[95];
  int rows = stbtt_BakeFontBitmap(assets::font_ttf, 0, kBakePixels, pixels_.data(), kAtlasWidth,
                                  kAtlasHeight, 32, 95, baked);
  if (rows <= 0) throw std::runtime_error("font atlas: the embedded font does not fit the atlas");
  for (int i = 0; i < 95; ++i) {
    const auto& b = baked[i];
    glyphs_[i] = {float(b.x0), float(b.y0), float(b.x1), float(b.y1), b.xoff, b.yoff, b.xadvance};
  }
  stbtt_fontinfo info;
  if (!stbtt_InitFont(&info, assets::font_ttf, 0)) throw std::runtime_error("font atlas: bad embedded font");
  int x0, y0, x1, y1;
  // Cap height from 'H' so text can be centred on a HUD strip.
  stbtt_GetCodepointBox(&info, 'H', &x0, &y0, &x1, &y1);
  ascent_ = float(y1) * stbtt_ScaleForPixelHeight(&info, kBakePixels);
}

float FontAtlas::measure(std::string_view text, float pixel_height) const {
  float s = pixel_height / kBakePixels, w = 0;
  for (char c : text) {
    int i = (c >= 32 && c <= 126) ? c - 32 : '?' - 32;
    w += glyphs_[i].advance * s;
  }
  return w;
}

float FontAtlas::append(DrawList& list, float x, float y, std::string_view text, float pixel_height,
                        Rgba color) const {
  const float s = pixel_height / kBakePixels;
  const uint32_t col = color.packed();
  const float iw = 1.0f / kAtlasWidth, ih = 1.0f / kAtlasHeight;
  float pen = x;
  for (char c : text) {
    int i = (c >= 32 && c <= 126) ? c - 32 : '?' - 32;
    const Glyph& g = glyphs_[i];
    if (g.x1 > g.x0) {
      float qx0 = pen + g.xoff * s, qy0 = y + g.yoff * s;
      float qx1 = qx0 + (g.x1 - g.x0) * s, qy1 = qy0 + (g.y1 - g.y0) * s;
      float u0 = g.x0 * iw, v0 = g.y0 * ih, u1 = g.x1 * iw, v1 = g.y1 * ih;
      Vertex a{qx0, qy0, u0, v0, col}, b{qx1, qy0, u1, v0, col}, cc{qx1, qy1, u1, v1, col},
          d{qx0, qy1, u0, v1, col};
      list.vertices.insert(list.vertices.end(), {a, b, cc, a, cc, d});
    }
    pen += g.advance * s;
  }
  ++list.stats.text_items;
  return pen - x;
}

}  // namespace skyisle::render
