// render/palette.h — every colour and size the renderer uses, in one place
// (so a restyle touches one file). The shipped palette is
// assets/palette.json, embedded at build time (render/embed_asset.cmake).
#pragma once
#include <cstdint>
#include <string>

namespace skyisle::render {

struct Rgba {
  uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
  // Packed little-endian as the GL vertex attribute reads it (r in the low byte).
  uint32_t packed() const { return uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24; }
  Rgba with_alpha(uint8_t alpha) const { return {r, g, b, alpha}; }
};

struct Palette {
  // Colours (JSON "colors" object; names below are the JSON keys).
  Rgba background, water, grid, map_border, island_fill, island_outline, objective_fill,
      objective_outline, capture_track, contested, red, blue, red_dark, blue_dark, glyph_outline,
      radar_red, radar_blue, jam_spot, jam_barrage, detect_link, shot_red, shot_blue, hit_flash,
      kill_marker, hp_back, hp_fill, hp_low, trail_red, trail_blue, hud_back, hud_text;
  // Sizes in pixels of a 720-pixel-high frame (scaled with the output height),
  // except grid_spacing_u (map units) and trail_length (positions kept per UAV).
  float uav_glyph = 0, glyph_outline_width = 0, hp_bar_width = 0, hp_bar_height = 0,
        hp_bar_offset = 0, line_width = 0, border_width = 0, radar_outline = 0, shot_width = 0,
        hit_flash_radius = 0, kill_marker_size = 0, trail_width = 0, capture_ring_width = 0,
        capture_ring_margin = 0, hud_font = 0, hud_height = 0, grid_spacing_u = 0,
        trail_length = 0, min_ui_scale = 0;

  Rgba team(int t) const { return t == 0 ? red : blue; }
  Rgba team_dark(int t) const { return t == 0 ? red_dark : blue_dark; }
  Rgba radar(int t) const { return t == 0 ? radar_red : radar_blue; }
  Rgba shot(int t) const { return t == 0 ? shot_red : shot_blue; }
  Rgba trail(int t) const { return t == 0 ? trail_red : trail_blue; }
};

// Parses a palette; every colour and size key is required. Throws
// std::runtime_error naming `source` and the field ("palette.json: colors.red: ...").
Palette parse_palette(const std::string& json_text, const std::string& source);
// The embedded assets/palette.json (parsed once per call; cheap).
Palette default_palette();
// Text of the embedded palette (tests edit a copy of it).
std::string default_palette_json();
// "#RRGGBB" or "#RRGGBBAA"; throws std::invalid_argument otherwise.
Rgba parse_color(const std::string& text);

}  // namespace skyisle::render
