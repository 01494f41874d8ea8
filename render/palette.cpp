// render/palette.cpp — loading the palette JSON (keys documented in palette.h).
#include "render/palette.h"

#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

namespace skyisle::render {
namespace assets {
extern const unsigned char palette_json[];
extern const std::size_t palette_json_size;
}  // namespace assets

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Tables mapping JSON keys to members keep the parser and the struct in step.
const std::pair<const char*, Rgba Palette::*> kColors[] = {
    {"background", &Palette::background}, {"water", &Palette::water},
    {"grid", &Palette::grid}, {"map_border", &Palette::map_border},
    {"island_fill", &Palette::island_fill}, {"island_outline", &Palette::island_outline},
    {"objective_fill", &Palette::objective_fill},
    {"objective_outline", &Palette::objective_outline},
    {"capture_track", &Palette::capture_track}, {"contested", &Palette::contested},
    {"red", &Palette::red}, {"blue", &Palette::blue}, {"red_dark", &Palette::red_dark},
    {"blue_dark", &Palette::blue_dark}, {"glyph_outline", &Palette::glyph_outline},
    {"radar_red", &Palette::radar_red}, {"radar_blue", &Palette::radar_blue},
    {"jam_spot", &Palette::jam_spot}, {"jam_barrage", &Palette::jam_barrage},
    {"detect_link", &Palette::detect_link}, {"shot_red", &Palette::shot_red},
    {"shot_blue", &Palette::shot_blue}, {"hit_flash", &Palette::hit_flash},
    {"kill_marker", &Palette::kill_marker}, {"hp_back", &Palette::hp_back},
    {"hp_fill", &Palette::hp_fill}, {"hp_low", &Palette::hp_low},
    {"trail_red", &Palette::trail_red}, {"trail_blue", &Palette::trail_blue},
    {"hud_back", &Palette::hud_back}, {"hud_text", &Palette::hud_text},
};

const std::pair<const char*, float Palette::*> kSizes[] = {
    {"uav_glyph", &Palette::uav_glyph}, {"glyph_outline", &Palette::glyph_outline_width},
    {"hp_bar_width", &Palette::hp_bar_width}, {"hp_bar_height", &Palette::hp_bar_height},
    {"hp_bar_offset", &Palette::hp_bar_offset}, {"line_width", &Palette::line_width},
    {"border_width", &Palette::border_width}, {"radar_outline", &Palette::radar_outline},
    {"shot_width", &Palette::shot_width}, {"hit_flash_radius", &Palette::hit_flash_radius},
    {"kill_marker", &Palette::kill_marker_size}, {"trail_width", &Palette::trail_width},
    {"capture_ring_width", &Palette::capture_ring_width},
    {"capture_ring_margin", &Palette::capture_ring_margin}, {"hud_font", &Palette::hud_font},
    {"hud_height", &Palette::hud_height}, {"grid_spacing_u", &Palette::grid_spacing_u},
    {"trail_length", &Palette::trail_length}, {"min_ui_scale", &Palette::min_ui_scale},
};

}  // namespace

Rgba parse_color(const std::string& text) {
  if ((text.size() != 7 && text.size() != 9) || text[0] != '#')
    throw std::invalid_argument("expected \"#RRGGBB\" or \"#RRGGBBAA\", got \"" + text + "\"");
  uint8_t v[4] = {0, 0, 0, 255};
  for (size_t i = 1, k = 0; i < text.size(); i += 2, ++k) {
    int hi = hex_digit(text[i]), lo = hex_digit(text[i + 1]);
    if (hi < 0 || lo < 0)
      throw std::invalid_argument("expected hex digits in \"" + text + "\"");
    v[k] = uint8_t(hi * 16 + lo);
  }
  return {v[0], v[1], v[2], v[3]};
}

Palette parse_palette(const std::string& json_text, const std::string& source) {
  using nlohmann::json;
  json j = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw std::runtime_error(source + ": not a JSON object");
  if (j.value("format", std::string()) != "skyisle.palette")
    throw std::runtime_error(source + ": format: expected \"skyisle.palette\"");
  if (!j.contains("colors") || !j["colors"].is_object())
    throw std::runtime_error(source + ": colors: missing object");
  if (!j.contains("sizes") || !j["sizes"].is_object())
    throw std::runtime_error(source + ": sizes: missing object");
  Palette p;
  const json& colors = j["colors"];
  for (const auto& [key, member] : kColors) {
    std::string where = source + ": colors." + key;
    if (!colors.contains(key) || !colors[key].is_string())
      throw std::runtime_error(where + ": missing colour string");
    try {
      p.*member = parse_color(colors[key].get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  const json& sizes = j["sizes"];
  for (const auto& [key, member] : kSizes) {
    std::string where = source + ": sizes." + key;
    if (!sizes.contains(key) || !sizes[key].is_number())
      throw std::runtime_error(where + ": missing number");
    double v = sizes[key].get<double>();
    if (!(v >= 0.0 && v < 10000.0)) throw std::runtime_error(where + ": must be in [0, 10000)");
    p.*member = float(v);
  }
  if (p.trail_length > 512) throw std::runtime_error(source + ": sizes.trail_length: at most 512");
  if (p.grid_spacing_u != 0 && p.grid_spacing_u < 1)
    throw std::runtime_error(source + ": sizes.grid_spacing_u: 0 (off) or >= 1");
  return p;
}

std::string default_palette_json() {
  return std::string(reinterpret_cast<const char*>(assets::palette_json), assets::palette_json_size);
}

Palette default_palette() { return parse_palette(default_palette_json(), "assets/palette.json"); }

}  // namespace skyisle::render
