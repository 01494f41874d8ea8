// tests/app/test_map_view.cpp — the editor canvas's map <-> screen view
// (app/ui/layout.h MapView) stays finite and screen-sized whatever the map: the
// editor opens scenarios that failed validation, so a map 1e39 or 1e-300 wide,
// negative or zero must give a canvas that fits the viewport, a positive finite
// scale and finite screen coordinates, and valid maps keep their exact view.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/ui/layout.h"

namespace skyisle::app::ui {
namespace {

bool finite(ImVec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

TEST(MapView, ValidMapsKeepTheirWholeMapAndScale) {
  // 1600x900: the viewport's content is 820 x 538 px (1 px/u for the 800 x 500 default).
  const MapView v = MapView::fit({360, 62}, {820, 538}, {800, 500});
  EXPECT_EQ(v.scale, 1.0f);
  EXPECT_EQ(v.map_size.x, 800.0);
  EXPECT_EQ(v.map_size.y, 500.0);
  EXPECT_EQ(v.canvas_size().x, 800.0f);
  EXPECT_EQ(v.to_screen({0, 500}).x, v.origin.x);
  for (double side : {50.0, 20000.0}) {
    const MapView w = MapView::fit({0, 0}, {200, 100}, {side, side});
    EXPECT_EQ(w.map_size.x, side);
    EXPECT_LE(w.canvas_size().x, 200.0f) << side;  // the largest valid map fits the narrowest viewport
  }
}

TEST(MapView, OutOfRangeMapsGiveABoundedFiniteView) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double sides[] = {1e39, 1e12, 1e-300, 5e-324, 0.0, -500.0, -1.7e308, 1.7e308, inf, -inf, nan};
  const ImVec2 avails[] = {{820, 538}, {200, -46}, {0, 0}, {7772, 7960}, {-100, -100}};
  for (double w : sides)
    for (double h : sides)
      for (ImVec2 avail : avails) {
        const MapView v = MapView::fit({360, 62}, avail, {w, h});
        SCOPED_TRACE(testing::Message() << "map " << w << " x " << h << " in " << avail.x << " x " << avail.y);
        ASSERT_TRUE(std::isfinite(v.scale));
        ASSERT_GT(v.scale, 0.0f);
        EXPECT_GE(v.map_size.x, MapView::kMinViewSide);
        EXPECT_LE(v.map_size.x, MapView::kMaxViewSide);
        EXPECT_GE(v.map_size.y, MapView::kMinViewSide);
        EXPECT_LE(v.map_size.y, MapView::kMaxViewSide);
        const ImVec2 c = v.canvas_size();
        EXPECT_GE(c.x, 1.0f);  // ImGui asserts on a zero-sized item
        EXPECT_GE(c.y, 1.0f);
        EXPECT_LE(c.x, std::max(avail.x, 1.0f) + 1.0f + 200.0f);  // fits, or the 0.01 px/u floor
        EXPECT_LE(c.y, std::max(avail.y, 1.0f) + 1.0f + 200.0f);
        EXPECT_TRUE(finite(v.origin));
        for (sim::Vec2 p : {sim::Vec2{w, h}, sim::Vec2{1e300, -1e300}, sim::Vec2{-inf, inf}, sim::Vec2{nan, nan}}) {
          const ImVec2 s = v.to_screen(p);
          EXPECT_TRUE(finite(s));
          EXPECT_LE(std::abs(s.x), MapView::kMaxScreenPx);
          EXPECT_LE(std::abs(s.y), MapView::kMaxScreenPx);
        }
      }
}

TEST(MapView, ClampedPixelLengths) {
  EXPECT_EQ(MapView::clamp_px(3.5f), 3.5f);
  EXPECT_EQ(MapView::clamp_px(std::numeric_limits<float>::infinity()), MapView::kMaxScreenPx);
  EXPECT_EQ(MapView::clamp_px(-std::numeric_limits<float>::infinity()), -MapView::kMaxScreenPx);
  EXPECT_TRUE(std::isfinite(MapView::clamp_px(std::numeric_limits<float>::quiet_NaN())));
}

}  // namespace
}  // namespace skyisle::app::ui
