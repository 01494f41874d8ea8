// tests/render/test_palette.cpp — the embedded palette and its error messages.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "render/palette.h"

namespace skyisle::render {
namespace {

TEST(Palette, EmbeddedPaletteMatchesTheAssetFile) {
  Palette p = default_palette();
  auto j = nlohmann::json::parse(default_palette_json());
  EXPECT_EQ(p.red, parse_color(j["colors"]["red"].get<std::string>()));
  EXPECT_EQ(p.blue, parse_color(j["colors"]["blue"].get<std::string>()));
  EXPECT_FLOAT_EQ(p.uav_glyph, j["sizes"]["uav_glyph"].get<float>());
  EXPECT_NE(p.red, p.blue);
}

TEST(Palette, ParsesColours) {
  EXPECT_EQ(parse_color("#ff8000"), (Rgba{255, 128, 0, 255}));
  EXPECT_EQ(parse_color("#00000080"), (Rgba{0, 0, 0, 128}));
  EXPECT_EQ(parse_color("#FFFFFF").packed(), 0xffffffffu);
  EXPECT_EQ((Rgba{1, 2, 3, 4}).packed(), 0x04030201u);
  EXPECT_THROW(parse_color("red"), std::invalid_argument);
  EXPECT_THROW(parse_color("#12345"), std::invalid_argument);
  EXPECT_THROW(parse_color("#gg0000"), std::invalid_argument);
}

TEST(Palette, ErrorsNameTheSourceAndTheField) {
  auto j = nlohmann::json::parse(default_palette_json());
  j["colors"].erase("water");
  try {
    parse_palette(j.dump(), "my.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "my.json: colors.water: missing colour string");
  }
  j = nlohmann::json::parse(default_palette_json());
  j["colors"]["red"] = "#zz0000";
  EXPECT_THROW(parse_palette(j.dump(), "my.json"), std::runtime_error);
  j = nlohmann::json::parse(default_palette_json());
  j["sizes"]["uav_glyph"] = -1;
  try {
    parse_palette(j.dump(), "my.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "my.json: sizes.uav_glyph: must be in [0, 10000)");
  }
  EXPECT_THROW(parse_palette("{not json", "my.json"), std::runtime_error);
}

}  // namespace
}  // namespace skyisle::render
