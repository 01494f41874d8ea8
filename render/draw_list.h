// render/draw_list.h — the abstract scene the GL pass draws (MuJoCo's mjvScene
// idea): plain triangles in pixel space, painter's order, no GL types. Lines,
// circles and glyphs are already expanded to triangles by the scene builder so
// the GL pass is one upload and one draw call per frame.
#pragma once
#include <cstdint>
#include <vector>

#include "render/palette.h"

namespace skyisle::render {

struct Vertex {
  float x, y;        // pixels, origin top-left, y down
  float u, v;        // font-atlas coordinates; u < 0 means "untextured, flat colour"
  uint32_t rgba;     // Rgba::packed()
};
static_assert(sizeof(Vertex) == 20, "GL attribute layout in gl_renderer.cpp assumes 20 bytes");

// What the builder drew, by kind — for tests and for the HUD of the viewer.
struct DrawStats {
  int uav_glyphs = 0, hp_bars = 0, radar_circles = 0, jam_sectors = 0, detect_links = 0,
      shot_lines = 0, hit_flashes = 0, kill_markers = 0, trail_segments = 0, island_fills = 0,
      capture_rings = 0, text_items = 0, hatched_islands = 0, unit_labels = 0,
      result_banners = 0;
};

struct DrawList {
  int width = 0, height = 0;
  Rgba clear;                    // colour outside everything
  std::vector<Vertex> vertices;  // triangle list, 3 per triangle
  DrawStats stats;

  void reset(int w, int h, Rgba c) {
    width = w;
    height = h;
    clear = c;
    vertices.clear();  // keeps capacity: no allocation per frame once warm
    stats = DrawStats{};
  }
  size_t triangle_count() const { return vertices.size() / 3; }
};

}  // namespace skyisle::render
