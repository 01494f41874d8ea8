// render/chart.h — line and bar charts drawn by skyisle itself (the
// experiment report's plots), built as a DrawList like every other frame so they
// go through the same GL pass and PNG writer. No GL here.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "render/draw_list.h"
#include "render/text.h"

namespace skyisle::render {

struct ChartSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  // optional shaded band (same length as x), e.g. mean +- CI
  Rgba color{200, 60, 50, 255};
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  double y_min = NAN, y_max = NAN;  // NaN: from the data
};

struct ChartBar {
  std::string label;
  double value = 0, lo = NAN, hi = NAN;  // optional error bar
  double reference = NAN;                 // optional marker (e.g. the paper's figure)
  Rgba color{200, 60, 50, 255};
};

struct BarChart {
  std::string title, y_label, reference_label = "paper";
  std::vector<ChartBar> bars;
  double y_min = 0, y_max = NAN;
};

// Distinct colours for series k (colour-blind friendly order).
Rgba chart_color(int k);

void build_line_chart(const LineChart& chart, const FontAtlas& font, int width, int height,
                      DrawList& out);
void build_bar_chart(const BarChart& chart, const FontAtlas& font, int width, int height,
                     DrawList& out);

// "Nice" axis ticks covering [lo, hi] (1-2-5 steps), at most `max_ticks`.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks);

}  // namespace skyisle::render
