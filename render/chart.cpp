// render/chart.cpp — see chart.h. Everything is expanded to pixel-space
// triangles (axes, grid, polylines as quads, bands as strips, bars, text).
#include "render/chart.h"

#include <algorithm>
#include <cstdio>

namespace skyisle::render {
namespace {

constexpr Rgba kBackground{255, 255, 255, 255};
constexpr Rgba kAxis{40, 40, 40, 255};
constexpr Rgba kGrid{225, 225, 225, 255};
constexpr Rgba kText{20, 20, 20, 255};

void tri(DrawList& l, float x0, float y0, float x1, float y1, float x2, float y2, Rgba c) {
  const uint32_t p = c.packed();
  l.vertices.push_back({x0, y0, -1, -1, p});
  l.vertices.push_back({x1, y1, -1, -1, p});
  l.vertices.push_back({x2, y2, -1, -1, p});
}

void rect(DrawList& l, float x0, float y0, float x1, float y1, Rgba c) {
  tri(l, x0, y0, x1, y0, x1, y1, c);
  tri(l, x0, y0, x1, y1, x0, y1, c);
}

void segment(DrawList& l, float x0, float y0, float x1, float y1, float w, Rgba c) {
  const float dx = x1 - x0, dy = y1 - y0;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len < 1e-6f) return;
  const float nx = -dy / len * w * 0.5f, ny = dx / len * w * 0.5f;
  tri(l, x0 + nx, y0 + ny, x1 + nx, y1 + ny, x1 - nx, y1 - ny, c);
  tri(l, x0 + nx, y0 + ny, x1 - nx, y1 - ny, x0 - nx, y0 - ny, c);
}

std::string tick_label(double v) {
  char buf[32];
  if (std::fabs(v) >= 1000 || (std::fabs(v - std::round(v)) < 1e-9))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else if (std::fabs(v * 10 - std::round(v * 10)) < 1e-9)
    std::snprintf(buf, sizeof buf, "%.1f", v);
  else
    std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// The plot frame shared by both chart kinds.
struct Frame {
  float left, right, top, bottom;
  double x0, x1, y0, y1;
  float px(double x) const { return left + float((x - x0) / (x1 - x0)) * (right - left); }
  float py(double y) const { return bottom - float((y - y0) / (y1 - y0)) * (bottom - top); }
};

void draw_axes(DrawList& out, const FontAtlas& font, const Frame& f, float fs,
               const std::string& title, const std::string& x_label, const std::string& y_label,
               bool x_ticks) {
  for (double t : nice_ticks(f.y0, f.y1, 8)) {
    const float y = f.py(t);
    segment(out, f.left, y, f.right, y, 1.0f, kGrid);
    const std::string s = tick_label(t);
    font.append(out, f.left - 6 - font.measure(s, fs), y + fs * 0.35f, s, fs, kText);
  }
  if (x_ticks) {
    for (double t : nice_ticks(f.x0, f.x1, 10)) {
      const float x = f.px(t);
      segment(out, x, f.top, x, f.bottom, 1.0f, kGrid);
      const std::string s = tick_label(t);
      font.append(out, x - font.measure(s, fs) * 0.5f, f.bottom + fs * 1.3f, s, fs, kText);
    }
  }
  segment(out, f.left, f.bottom, f.right, f.bottom, 1.5f, kAxis);
  segment(out, f.left, f.top, f.left, f.bottom, 1.5f, kAxis);
  const float W = float(out.width);
  font.append(out, (W - font.measure(title, fs * 1.3f)) * 0.5f, fs * 1.6f, title, fs * 1.3f, kText);
  if (!x_label.empty())
    font.append(out, (f.left + f.right - font.measure(x_label, fs)) * 0.5f, f.bottom + fs * 2.7f,
                x_label, fs, kText);
  if (!y_label.empty()) font.append(out, 8, f.top - fs * 0.6f, y_label, fs, kText);
}

}  // namespace

Rgba chart_color(int k) {
  static constexpr Rgba colors[] = {{0, 114, 178, 255},  {213, 94, 0, 255},  {0, 158, 115, 255},
                                    {204, 121, 167, 255}, {230, 159, 0, 255}, {86, 180, 233, 255},
                                    {120, 120, 120, 255}, {240, 228, 66, 255}};
  return colors[size_t(k) % (sizeof colors / sizeof colors[0])];
}

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!(hi > lo) || max_ticks < 2) return ticks;
  const double raw = (hi - lo) / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::fabs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

void build_line_chart(const LineChart& c, const FontAtlas& font, int width, int height,
                      DrawList& out) {
  out.reset(width, height, kBackground);
  const float fs = std::max(11.0f, float(height) / 36.0f);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : c.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      const double lo = i < s.lo.size() ? std::min(s.lo[i], s.y[i]) : s.y[i];
      const double hi = i < s.hi.size() ? std::max(s.hi[i], s.y[i]) : s.y[i];
      y0 = std::min(y0, lo);
      y1 = std::max(y1, hi);
    }
  if (!(x1 > x0)) { x0 = 0; x1 = std::max(1.0, x1); }
  if (!std::isnan(c.y_min)) y0 = c.y_min;
  if (!std::isnan(c.y_max)) y1 = c.y_max;
  if (!(y1 > y0)) { y0 = std::isfinite(y0) ? y0 - 1 : 0; y1 = y0 + 2; }
  const double pad = (y1 - y0) * 0.05;
  Frame f{fs * 5.0f, float(width) - fs * 1.5f, fs * 3.2f, float(height) - fs * 4.2f,
          x0, x1, y0 - pad, y1 + pad};
  rect(out, 0, 0, float(width), float(height), kBackground);
  draw_axes(out, font, f, fs, c.title, c.x_label, c.y_label, true);
  for (const auto& s : c.series) {
    if (s.lo.size() == s.x.size() && s.hi.size() == s.x.size()) {
      const Rgba band = s.color.with_alpha(60);
      for (size_t i = 0; i + 1 < s.x.size(); ++i) {
        const float xa = f.px(s.x[i]), xb = f.px(s.x[i + 1]);
        tri(out, xa, f.py(s.lo[i]), xb, f.py(s.lo[i + 1]), xb, f.py(s.hi[i + 1]), band);
        tri(out, xa, f.py(s.lo[i]), xb, f.py(s.hi[i + 1]), xa, f.py(s.hi[i]), band);
      }
    }
  }
  for (const auto& s : c.series)
    for (size_t i = 0; i + 1 < s.x.size(); ++i)
      segment(out, f.px(s.x[i]), f.py(s.y[i]), f.px(s.x[i + 1]), f.py(s.y[i + 1]), 2.2f, s.color);
  // Legend, top-left inside the frame.
  float ly = f.top + fs * 1.2f;
  for (const auto& s : c.series) {
    rect(out, f.left + 10, ly - fs * 0.45f, f.left + 34, ly - fs * 0.2f, s.color);
    font.append(out, f.left + 40, ly, s.label, fs, kText);
    ly += fs * 1.3f;
  }
}

void build_bar_chart(const BarChart& c, const FontAtlas& font, int width, int height,
                     DrawList& out) {
  out.reset(width, height, kBackground);
  const float fs = std::max(11.0f, float(height) / 36.0f);
  double y1 = -INFINITY;
  for (const auto& b : c.bars) {
    y1 = std::max(y1, b.value);
    if (!std::isnan(b.hi)) y1 = std::max(y1, b.hi);
    if (!std::isnan(b.reference)) y1 = std::max(y1, b.reference);
  }
  if (!std::isnan(c.y_max)) y1 = c.y_max;
  if (!(y1 > c.y_min)) y1 = c.y_min + 1;
  Frame f{fs * 5.0f, float(width) - fs * 1.5f, fs * 3.2f, float(height) - fs * 4.2f,
          0, double(std::max<size_t>(1, c.bars.size())), c.y_min, y1 + (y1 - c.y_min) * 0.08};
  rect(out, 0, 0, float(width), float(height), kBackground);
  draw_axes(out, font, f, fs, c.title, "", c.y_label, false);
  bool any_reference = false;
  for (size_t i = 0; i < c.bars.size(); ++i) {
    const ChartBar& b = c.bars[i];
    const float xa = f.px(double(i) + 0.2), xb = f.px(double(i) + 0.8), xm = (xa + xb) * 0.5f;
    rect(out, xa, f.py(std::max(b.value, c.y_min)), xb, f.py(c.y_min), b.color);
    if (!std::isnan(b.lo) && !std::isnan(b.hi)) {
      segment(out, xm, f.py(b.lo), xm, f.py(b.hi), 2.0f, kAxis);
      segment(out, xm - 8, f.py(b.lo), xm + 8, f.py(b.lo), 2.0f, kAxis);
      segment(out, xm - 8, f.py(b.hi), xm + 8, f.py(b.hi), 2.0f, kAxis);
    }
    if (!std::isnan(b.reference)) {
      any_reference = true;
      const float yr = f.py(b.reference);
      segment(out, xa - 4, yr, xb + 4, yr, 3.0f, Rgba{0, 0, 0, 255});
    }
    font.append(out, xm - font.measure(b.label, fs) * 0.5f, f.bottom + fs * 1.3f, b.label, fs, kText);
  }
  if (any_reference) {
    const float lx = f.right - fs * 12, ly = f.top + fs * 1.2f;
    segment(out, lx, ly - fs * 0.3f, lx + 24, ly - fs * 0.3f, 3.0f, Rgba{0, 0, 0, 255});
    font.append(out, lx + 30, ly, c.reference_label, fs, kText);
  }
}

}  // namespace skyisle::render
