// render/scene.cpp — what a frame shows: water and border, islands and
// the capture ring, radar circles, jam sectors, trails, detection links, shots,
// hits, kill markers, UAV glyphs with HP bars, the HUD. Painter's order below is
// the layer order. All geometry is expanded to triangles in pixel space.
#include "render/scene.h"

#include <GL/glu.h>  // tessellator only: CPU callbacks, no GL calls

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>
#include <string>

#include "sim/scenario/geometry.h"

namespace skyisle::render {

using sim::Vec2;

namespace {
// The fields a live world and a recorded frame share (sim::RecordingFrame records
// exactly these of sim::WorldState).
template <typename Source>
FrameView common_view(const Source& src, const int team_size[2]) {
  FrameView v;
  v.step = src.step;
  v.team_size[0] = team_size[0];
  v.team_size[1] = team_size[1];
  v.uavs = src.uavs;
  v.tracks[0] = src.tracks[0];
  v.tracks[1] = src.tracks[1];
  v.events = src.events;
  v.capture_holder = src.capture_holder;
  v.capture_progress = src.capture_progress;
  v.contested = src.contested;
  v.captured_by = src.captured_by;
  return v;
}
}  // namespace

FrameView view_of(const sim::WorldState& w) {
  FrameView v = common_view(w, w.team_size);
  for (size_t i = 0; i < w.uavs.size() && i < w.episode_reward.size(); ++i)
    v.score[w.uavs[i].team & 1] += w.episode_reward[i];
  v.rewards = w.reward;
  v.done = w.done();
  v.winner = w.winner;
  v.end_reason = w.end_reason;
  return v;
}

FrameView view_of(const sim::RecordingFrame& f, const int team_size[2], const double score[2]) {
  FrameView v = common_view(f, team_size);
  v.score[0] = score[0];
  v.score[1] = score[1];
  v.rewards = f.rewards;
  return v;
}

// ---------------------------------------------------------------- tessellation
namespace {
struct TessState {
  std::vector<Vec2> out;
  std::deque<std::array<GLdouble, 3>> extra;  // combine-callback vertices must stay put
  GLenum error = 0;
};
void APIENTRY tess_vertex(void* vertex, void* user) {
  auto* p = static_cast<GLdouble*>(vertex);
  static_cast<TessState*>(user)->out.push_back({p[0], p[1]});
}
void APIENTRY tess_begin(GLenum, void*) {}
void APIENTRY tess_end(void*) {}
// An edge-flag callback makes GLU emit independent triangles only (no fans/strips).
void APIENTRY tess_edge(GLboolean, void*) {}
void APIENTRY tess_combine(GLdouble coords[3], void*[4], GLfloat[4], void** out, void* user) {
  auto* s = static_cast<TessState*>(user);
  s->extra.emplace_back();
  GLdouble* v = s->extra.back().data();
  v[0] = coords[0];
  v[1] = coords[1];
  v[2] = 0;
  *out = v;
}
void APIENTRY tess_error(GLenum err, void* user) { static_cast<TessState*>(user)->error = err; }
}  // namespace

std::vector<Vec2> tessellate_polygon(const std::vector<Vec2>& outline) {
  if (outline.size() < 3) return {};
  std::vector<GLdouble> coords(outline.size() * 3);
  for (size_t i = 0; i < outline.size(); ++i) {
    coords[i * 3] = outline[i].x;
    coords[i * 3 + 1] = outline[i].y;
    coords[i * 3 + 2] = 0;
  }
  GLUtesselator* tess = gluNewTess();
  if (!tess) throw std::runtime_error("GLU tessellator: out of memory");
  TessState st;
  using Cb = void(APIENTRY*)();
  gluTessCallback(tess, GLU_TESS_BEGIN_DATA, reinterpret_cast<Cb>(&tess_begin));
  gluTessCallback(tess, GLU_TESS_VERTEX_DATA, reinterpret_cast<Cb>(&tess_vertex));
  gluTessCallback(tess, GLU_TESS_END_DATA, reinterpret_cast<Cb>(&tess_end));
  gluTessCallback(tess, GLU_TESS_EDGE_FLAG_DATA, reinterpret_cast<Cb>(&tess_edge));
  gluTessCallback(tess, GLU_TESS_COMBINE_DATA, reinterpret_cast<Cb>(&tess_combine));
  gluTessCallback(tess, GLU_TESS_ERROR_DATA, reinterpret_cast<Cb>(&tess_error));
  gluTessProperty(tess, GLU_TESS_WINDING_RULE, GLU_TESS_WINDING_NONZERO);
  gluTessNormal(tess, 0, 0, 1);
  gluTessBeginPolygon(tess, &st);
  gluTessBeginContour(tess);
  for (size_t i = 0; i < outline.size(); ++i) gluTessVertex(tess, &coords[i * 3], &coords[i * 3]);
  gluTessEndContour(tess);
  gluTessEndPolygon(tess);
  gluDeleteTess(tess);
  if (st.error != 0)
    throw std::runtime_error(std::string("GLU tessellator: ") +
                             reinterpret_cast<const char*>(gluErrorString(st.error)));
  return std::move(st.out);
}

// ---------------------------------------------------------------- primitives
namespace {

constexpr float kTau = 6.28318530718f;

struct Painter {
  DrawList& list;
  void tri(PixelPoint a, PixelPoint b, PixelPoint c, uint32_t col) {
    list.vertices.push_back({a.x, a.y, -1, 0, col});
    list.vertices.push_back({b.x, b.y, -1, 0, col});
    list.vertices.push_back({c.x, c.y, -1, 0, col});
  }
  void quad(PixelPoint a, PixelPoint b, PixelPoint c, PixelPoint d, uint32_t col) {
    tri(a, b, c, col);
    tri(a, c, d, col);
  }
  void rect(float x0, float y0, float x1, float y1, Rgba col) {
    quad({x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, col.packed());
  }
  // A segment as a quad of `width` pixels, extended by half the width at both
  // ends so consecutive segments of a polyline join without notches.
  void line(PixelPoint a, PixelPoint b, float width, Rgba col, bool caps = true) {
    float dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
    if (len < 1e-4f) return;
    float ux = dx / len, uy = dy / len, h = width * 0.5f;
    float ex = caps ? ux * h : 0, ey = caps ? uy * h : 0;
    float nx = -uy * h, ny = ux * h;
    PixelPoint p0{a.x - ex + nx, a.y - ey + ny}, p1{b.x + ex + nx, b.y + ey + ny},
        p2{b.x + ex - nx, b.y + ey - ny}, p3{a.x - ex - nx, a.y - ey - ny};
    quad(p0, p1, p2, p3, col.packed());
  }
  static int segments_for(float radius_px) {
    return std::clamp(int(radius_px * 0.6f), 16, 128);
  }
  void disc(PixelPoint c, float r, Rgba col) { sector(c, r, 0, kTau, col); }
  // Filled circular sector from pixel-space angle a0 sweeping `sweep` radians.
  void sector(PixelPoint c, float r, float a0, float sweep, Rgba col) {
    int n = std::max(2, int(segments_for(r) * std::fabs(sweep) / kTau) + 1);
    uint32_t pc = col.packed();
    PixelPoint prev{c.x + r * std::cos(a0), c.y + r * std::sin(a0)};
    for (int i = 1; i <= n; ++i) {
      float a = a0 + sweep * float(i) / float(n);
      PixelPoint p{c.x + r * std::cos(a), c.y + r * std::sin(a)};
      tri(c, prev, p, pc);
      prev = p;
    }
  }
  // Ring (annulus) arc between radii r - w/2 and r + w/2.
  void arc(PixelPoint c, float r, float w, float a0, float sweep, Rgba col) {
    int n = std::max(2, int(segments_for(r) * std::fabs(sweep) / kTau) + 1);
    float ri = std::max(0.0f, r - w * 0.5f), ro = r + w * 0.5f;
    uint32_t pc = col.packed();
    for (int i = 0; i < n; ++i) {
      float t0 = a0 + sweep * float(i) / float(n), t1 = a0 + sweep * float(i + 1) / float(n);
      PixelPoint i0{c.x + ri * std::cos(t0), c.y + ri * std::sin(t0)};
      PixelPoint o0{c.x + ro * std::cos(t0), c.y + ro * std::sin(t0)};
      PixelPoint i1{c.x + ri * std::cos(t1), c.y + ri * std::sin(t1)};
      PixelPoint o1{c.x + ro * std::cos(t1), c.y + ro * std::sin(t1)};
      quad(i0, o0, o1, i1, pc);
    }
  }
  void circle(PixelPoint c, float r, float w, Rgba col) { arc(c, r, w, 0, kTau, col); }
};

// Hatching of a captured island and the labels' size (a fraction of the HUD
// font), in pixels of a 720-pixel-high frame.
constexpr float kHatchSpacing = 9.0f, kHatchWidth = 2.0f, kLabelFont = 0.72f;

// Diagonal stripes clipped to a simple polygon (concave too): each line
// x + y = c is cut at the outline's crossings and drawn between pairs of them
// (even-odd), in pixel space.
void hatch(Painter& pt, const Camera& cam, const std::vector<Vec2>& outline, float spacing, float width, Rgba col) {
  if (outline.size() < 3 || spacing < 1) return;
  float lo = 1e30f, hi = -1e30f;
  for (Vec2 v : outline) {
    PixelPoint p = cam.to_pixel(v);
    lo = std::min(lo, p.x + p.y);
    hi = std::max(hi, p.x + p.y);
  }
  float xs[64];
  for (float c = lo + spacing * 0.5f; c < hi; c += spacing) {
    int n = 0;
    for (size_t i = 0; i < outline.size() && n < 64; ++i) {
      PixelPoint p = cam.to_pixel(outline[i]), q = cam.to_pixel(outline[(i + 1) % outline.size()]);
      float a = p.x + p.y - c, b = q.x + q.y - c;
      if ((a > 0) == (b > 0)) continue;
      float t = a / (a - b);
      xs[n++] = p.x + t * (q.x - p.x);
    }
    std::sort(xs, xs + n);
    for (int j = 0; j + 1 < n; j += 2) pt.line({xs[j], c - xs[j]}, {xs[j + 1], c - xs[j + 1]}, width, col, false);
  }
}

// Map heading (CCW from +x, y up) -> pixel-space angle (y down).
float pixel_angle(float heading) { return -heading; }

PixelPoint local(PixelPoint c, float ang, float fwd, float side, float s) {
  // `side` positive to the UAV's left (CCW of heading) — in pixel space that
  // is the negative-angle normal because y points down.
  float ca = std::cos(ang), sa = std::sin(ang);
  return {c.x + s * (fwd * ca + side * sa), c.y + s * (fwd * sa - side * ca)};
}

}  // namespace

// ---------------------------------------------------------------- builder
SceneBuilder::SceneBuilder(const sim::Scenario& scenario, const Palette& palette, const FontAtlas& font)
    : scenario_(scenario), palette_(palette), font_(&font), tally_(scenario) {
  islands_.reserve(scenario.islands.size());
  for (const auto& isl : scenario.islands) {
    IslandMesh m;
    m.outline = sim::island_outline(isl);
    m.triangles = tessellate_polygon(m.outline);
    m.objective = isl.objective;
    if (isl.objective && objective_ < 0) objective_ = int(islands_.size());
    // Area centroid (for the capture ring); falls back to the vertex mean.
    double a2 = 0, cx = 0, cy = 0;
    for (size_t i = 0; i < m.outline.size(); ++i) {
      Vec2 p = m.outline[i], q = m.outline[(i + 1) % m.outline.size()];
      double c = sim::cross(p, q);
      a2 += c;
      cx += (p.x + q.x) * c;
      cy += (p.y + q.y) * c;
    }
    if (std::fabs(a2) > 1e-9) {
      m.centroid = {cx / (3 * a2), cy / (3 * a2)};
    } else if (!m.outline.empty()) {
      for (Vec2 p : m.outline) m.centroid = m.centroid + p * (1.0 / double(m.outline.size()));
    }
    for (Vec2 p : m.outline) m.radius = std::max(m.radius, sim::length(p - m.centroid));
    islands_.push_back(std::move(m));
  }
  trail_len_ = std::max(0, int(palette_.trail_length));
}

float SceneBuilder::ui_scale(int height) const {
  // Sizes are authored for a 720-pixel frame; never shrink below min_ui_scale
  // so small goldens stay legible.
  return std::max(palette_.min_ui_scale, float(height) / 720.0f);
}

Camera SceneBuilder::default_camera(int width, int height) const {
  float s = ui_scale(height);
  return Camera::fit_map(scenario_.map_size, width, height, hud_height(height), 8.0f * s);
}

Camera SceneBuilder::region_camera(const Region& region, int width, int height) const {
  float s = ui_scale(height);
  return Camera::fit_region(region, width, height, hud_height(height), 8.0f * s);
}

void SceneBuilder::clear_trails() {
  last_step_ = -1;
  std::fill(trail_count_.begin(), trail_count_.end(), 0);
}

void SceneBuilder::observe(const FrameView& f) {
  // Elimination and capture end the battle in a terminal state (Phi = 0); the
  // time limit does not (sim/world/rewards.h).
  const bool terminal = f.done && (f.end_reason == sim::EndReason::Elimination || f.end_reason == sim::EndReason::Capture);
  tally_.add(f.step, f.uavs, f.capture_holder, f.capture_progress, f.rewards, terminal);
  if (trail_len_ == 0) return;
  if (trail_uavs_ != f.uavs.size()) {
    trail_uavs_ = f.uavs.size();
    trail_.assign(trail_uavs_ * size_t(trail_len_), Vec2{});
    trail_count_.assign(trail_uavs_, 0);
    trail_head_.assign(trail_uavs_, 0);
    last_step_ = -1;
  }
  if (f.step == last_step_) return;
  bool contiguous = last_step_ >= 0 && f.step == last_step_ + 1;
  for (size_t i = 0; i < trail_uavs_; ++i) {
    if (!contiguous) trail_count_[i] = 0;
    if (!f.uavs[i].alive) continue;  // a dead unit's trail freezes where it fell
    size_t base = i * size_t(trail_len_);
    trail_[base + size_t(trail_head_[i])] = {f.uavs[i].x, f.uavs[i].y};
    trail_head_[i] = (trail_head_[i] + 1) % trail_len_;
    trail_count_[i] = std::min(trail_count_[i] + 1, trail_len_);
  }
  last_step_ = f.step;
}

// One frame's drawing state, shared by the passes of build() in their order.
struct SceneBuilder::BuildPass {
  const FrameView& f;
  const Camera& cam;
  DrawList& out;
  Painter pt;
  float s;   // UI scale of this frame size
  double k;  // pixels per map unit
};

void SceneBuilder::build(const FrameView& f, const Camera& cam, DrawList& out) const {
  // The clear colour is the water: the map area, most of the frame, then costs
  // no fill (llvmpipe is fill-bound at 1280x720); the margins are painted instead.
  out.reset(cam.width(), cam.height(), palette_.water);
  if (out.vertices.capacity() < 60000) out.vertices.reserve(60000);
  BuildPass pass{f, cam, out, Painter{out}, ui_scale(cam.height()), cam.scale()};
  // Back to front: map, islands, sensor ranges, trails, detections, this step's
  // shots and hits, wrecks, units, labels, and the header on top.
  draw_map(pass);
  draw_islands(pass);
  draw_sensors(pass);
  draw_trails(pass);
  draw_detections(pass);
  draw_events(pass);
  draw_wrecks(pass);
  draw_uavs(pass);
  draw_labels(pass);
  draw_hud(pass);
}

// Water, grid, border.
void SceneBuilder::draw_map(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  {
    PixelPoint a = px(0, scenario_.map_size.y), b = px(scenario_.map_size.x, 0);
    const float W = float(cam.width()), H = float(cam.height());
    const float x0 = std::clamp(a.x, 0.0f, W), x1 = std::clamp(b.x, 0.0f, W);
    const float y0 = std::clamp(a.y, 0.0f, H), y1 = std::clamp(b.y, 0.0f, H);
    if (y0 > 0) pt.rect(0, 0, W, y0, P.background);
    if (y1 < H) pt.rect(0, y1, W, H, P.background);
    if (x0 > 0) pt.rect(0, y0, x0, y1, P.background);
    if (x1 < W) pt.rect(x1, y0, W, y1, P.background);
    if (P.grid_spacing_u >= 1) {
      for (double x = P.grid_spacing_u; x < scenario_.map_size.x; x += P.grid_spacing_u)
        pt.line(px(x, 0), px(x, scenario_.map_size.y), 1.0f * s, P.grid, false);
      for (double y = P.grid_spacing_u; y < scenario_.map_size.y; y += P.grid_spacing_u)
        pt.line(px(0, y), px(scenario_.map_size.x, y), 1.0f * s, P.grid, false);
    }
    float bw = P.border_width * s;
    PixelPoint c{a.x, b.y}, d{b.x, a.y};
    pt.line(a, d, bw, P.map_border);
    pt.line(d, b, bw, P.map_border);
    pt.line(b, c, bw, P.map_border);
    pt.line(c, a, bw, P.map_border);
  }
}

// Islands (filled, outlined) and the objective's capture ring (sim/world/capture.h).
// A captured objective keeps its fill and gets the capturer's hatching and
// outline, so that side's units (same colour) stay visible on it.
void SceneBuilder::draw_islands(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  for (const IslandMesh& m : islands_) {
    uint32_t fc = (m.objective ? P.objective_fill : P.island_fill).packed();
    for (size_t i = 0; i + 2 < m.triangles.size(); i += 3)
      pt.tri(cam.to_pixel(m.triangles[i]), cam.to_pixel(m.triangles[i + 1]),
             cam.to_pixel(m.triangles[i + 2]), fc);
    ++out.stats.island_fills;
    const bool captured = m.objective && f.captured_by >= 0;
    if (captured) {
      hatch(pt, cam, m.outline, kHatchSpacing * s, kHatchWidth * s, P.team(f.captured_by & 1).with_alpha(150));
      ++out.stats.hatched_islands;
    }
    Rgba oc = captured ? P.team(f.captured_by & 1) : m.objective ? P.objective_outline : P.island_outline;
    float ow = P.line_width * s * (captured ? 2.0f : 1.0f);
    for (size_t i = 0; i < m.outline.size(); ++i)
      pt.line(cam.to_pixel(m.outline[i]), cam.to_pixel(m.outline[(i + 1) % m.outline.size()]), ow, oc);
    if (m.objective) {
      PixelPoint c = cam.to_pixel(m.centroid);
      float r = float(m.radius * k) + P.capture_ring_margin * s, w = P.capture_ring_width * s;
      pt.circle(c, r, w, P.capture_track);
      float prog = std::clamp(f.captured_by >= 0 ? 1.0f : f.capture_progress, 0.0f, 1.0f);
      int holder = f.captured_by >= 0 ? f.captured_by : f.capture_holder;
      // Progress sweeps clockwise from 12 o'clock (pixel angle -pi/2, positive =
      // clockwise); the tick there marks start and finish, like a gauge's zero.
      if (holder >= 0 && prog > 0) pt.arc(c, r, w, -kTau / 4, kTau * prog, P.team(holder));
      pt.line({c.x, c.y - r - w}, {c.x, c.y - r + w}, 2.0f * s, P.objective_outline, false);
      if (f.contested) pt.circle(c, r + w, 1.5f * s, P.contested);
      ++out.stats.capture_rings;
    }
  }
}

// Radar ranges (outlines only: overlapping fills would tint the island) and
// jam sectors (README "The world": range and half-angle from the scenario),
// filled in the jammer mode's colour and outlined so they read as sectors.
void SceneBuilder::draw_sensors(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  const int K = scenario_.ew.frequencies;
  for (const auto& u : f.uavs) {
    if (!u.alive) continue;
    PixelPoint c = px(u.x, u.y);
    if (u.radar > 0 && u.radar_range > 0) {
      Rgba col = P.radar(u.team & 1);
      pt.circle(c, float(u.radar_range * k), P.radar_outline * s, col.with_alpha(uint8_t(std::min(255, col.a * 3))));
      ++out.stats.radar_circles;
    }
    if (scenario_.ew.enabled && u.type == sim::UavType::Fighter && u.jammer > 0) {
      bool barrage = u.jammer > K;
      float half = float(scenario_.ew.jam_sector), r = float(scenario_.ew.jam_range * k);
      float a0 = pixel_angle(u.heading) - half;
      Rgba col = barrage ? P.jam_barrage : P.jam_spot, edge = col.with_alpha(230);
      pt.sector(c, r, a0, 2 * half, col);
      // Edges drawn twice (dark under, mode colour over) read on water and sand alike.
      const PixelPoint e0{c.x + r * std::cos(a0), c.y + r * std::sin(a0)};
      const PixelPoint e1{c.x + r * std::cos(a0 + 2 * half), c.y + r * std::sin(a0 + 2 * half)};
      for (int pass = 0; pass < 2; ++pass) {
        const float ew = (pass == 0 ? 3.0f : 1.5f) * s;
        const Rgba ec = pass == 0 ? P.glyph_outline.with_alpha(140) : edge;
        pt.line(c, e0, ew, ec);
        pt.line(c, e1, ew, ec);
        pt.arc(c, r, ew, a0, 2 * half, ec);
      }
      ++out.stats.jam_sectors;
    }
  }
}

// Trails (oldest faintest).
void SceneBuilder::draw_trails(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  if (trail_len_ > 0 && trail_uavs_ == f.uavs.size()) {
    for (size_t i = 0; i < trail_uavs_; ++i) {
      int n = trail_count_[i];
      if (n < 2) continue;
      Rgba col = P.trail(f.uavs[i].team & 1);
      size_t base = i * size_t(trail_len_);
      int first = (trail_head_[i] - n + trail_len_) % trail_len_;
      for (int j = 0; j + 1 < n; ++j) {
        Vec2 a = trail_[base + size_t((first + j) % trail_len_)];
        Vec2 b = trail_[base + size_t((first + j + 1) % trail_len_)];
        uint8_t alpha = uint8_t(col.a * float(j + 1) / float(n));
        pt.line(cam.to_pixel(a), cam.to_pixel(b), P.trail_width * s, col.with_alpha(alpha));
        ++out.stats.trail_segments;
      }
    }
  }
}

// Detection links: detector -> detected enemy inside its (jammed) radar range
// and in the team picture (sim/world/sensing.h).
void SceneBuilder::draw_detections(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < f.team_size[t]; ++i) {
      const sim::UavState* u = f.uav(t, i);
      if (!u || !u->alive || u->radar <= 0) continue;
      for (int e = 0; e < f.team_size[1 - t]; ++e) {
        const sim::UavState* v = f.uav(1 - t, e);
        if (!v || !v->alive) continue;
        if (!f.tracks[t].empty() && (size_t(e) >= f.tracks[t].size() || !f.tracks[t][size_t(e)].seen)) continue;
        double dx = v->x - u->x, dy = v->y - u->y;
        if (dx * dx + dy * dy > double(u->radar_range) * u->radar_range) continue;
        pt.line(px(u->x, u->y), px(v->x, v->y), 1.0f * s, P.detect_link);
        ++out.stats.detect_links;
      }
    }
  }
}

// Shots and hits of this step (events, sim/world/world.h).
void SceneBuilder::draw_events(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  for (const auto& ev : f.events) {
    const sim::UavState* a = f.uav(ev.team, ev.unit);
    const sim::UavState* b = f.uav(1 - ev.team, ev.target);
    if (!a || !b) continue;
    if (ev.type == sim::EventType::Shot) {
      pt.line(px(a->x, a->y), px(b->x, b->y), P.shot_width * s, P.shot(ev.team));
      ++out.stats.shot_lines;
    } else if (ev.type == sim::EventType::Hit || ev.type == sim::EventType::Kill) {
      PixelPoint c = px(b->x, b->y);
      float r = P.hit_flash_radius * s * (ev.type == sim::EventType::Kill ? 1.5f : 1.0f);
      pt.disc(c, r, P.hit_flash);
      ++out.stats.hit_flashes;
    }
  }
}

// Kill markers where destroyed units fell: small and in the side's dark
// colour, under the glyphs and labels, so piled-up wrecks stay quiet.
void SceneBuilder::draw_wrecks(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  for (const auto& u : f.uavs) {
    if (u.alive) continue;
    PixelPoint c = px(u.x, u.y);
    float h = P.kill_marker_size * s * 0.4f, w = 1.5f * s;
    pt.line({c.x - h, c.y - h}, {c.x + h, c.y + h}, w + 2 * s, P.team_dark(u.team & 1));
    pt.line({c.x - h, c.y + h}, {c.x + h, c.y - h}, w + 2 * s, P.team_dark(u.team & 1));
    pt.line({c.x - h, c.y - h}, {c.x + h, c.y + h}, w, P.kill_marker);
    pt.line({c.x - h, c.y + h}, {c.x + h, c.y - h}, w, P.kill_marker);
    ++out.stats.kill_markers;
  }
}

// UAV glyphs (fighter = notched arrow, recon = diamond with a hub) and HP bars.
void SceneBuilder::draw_uavs(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  for (const auto& u : f.uavs) {
    if (!u.alive) continue;
    PixelPoint c = px(u.x, u.y);
    float ang = pixel_angle(u.heading), g = P.uav_glyph * s * 0.5f;
    float go = g + P.glyph_outline_width * s * 1.4f;
    uint32_t body = P.team(u.team & 1).packed(), edge = P.glyph_outline.packed();
    if (u.type == sim::UavType::Fighter) {
      for (int pass = 0; pass < 2; ++pass) {
        float sz = pass == 0 ? go : g;
        uint32_t col = pass == 0 ? edge : body;
        PixelPoint tip = local(c, ang, 1.0f, 0, sz), lb = local(c, ang, -0.75f, 0.7f, sz),
                   notch = local(c, ang, -0.35f, 0, sz), rb = local(c, ang, -0.75f, -0.7f, sz);
        pt.tri(tip, lb, notch, col);
        pt.tri(tip, notch, rb, col);
      }
    } else {
      for (int pass = 0; pass < 2; ++pass) {
        float sz = pass == 0 ? go : g;
        uint32_t col = pass == 0 ? edge : body;
        pt.quad(local(c, ang, 1.0f, 0, sz), local(c, ang, 0, 0.6f, sz), local(c, ang, -0.8f, 0, sz),
                local(c, ang, 0, -0.6f, sz), col);
      }
      pt.disc(c, g * 0.28f, P.glyph_outline);
    }
    ++out.stats.uav_glyphs;
    double max_hp = scenario_.uav(u.type).hit_points;
    float frac = max_hp > 0 ? std::clamp(float(u.hp / max_hp), 0.0f, 1.0f) : 0.0f;
    float bw = P.hp_bar_width * s, bh = P.hp_bar_height * s, top = c.y - P.hp_bar_offset * s;
    pt.rect(c.x - bw * 0.5f - s, top - s, c.x + bw * 0.5f + s, top + bh + s, P.hp_back);
    pt.rect(c.x - bw * 0.5f, top, c.x - bw * 0.5f + bw * frac, top + bh, frac < 0.35f ? P.hp_low : P.hp_fill);
    ++out.stats.hp_bars;
  }
}

// Unit labels: type letter + unit index in its side (the index events and
//  CSV exports use), below right of the glyph on a dark plate; a fallen
//  unit's label is dimmed beside its cross.
void SceneBuilder::draw_labels(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  const auto px = [&pass](double x, double y) { return pass.cam.to_pixel({x, y}); };
  if (labels_) {
    const float ls = P.hud_font * s * kLabelFont, pad = 1.5f * s;
    char lb[16];
    for (int t = 0; t < 2; ++t) {
      for (int i = 0; i < f.team_size[t]; ++i) {
        const sim::UavState* u = f.uav(t, i);
        if (!u) continue;
        PixelPoint c = px(u->x, u->y);
        std::snprintf(lb, sizeof lb, "%c%d", u->type == sim::UavType::Fighter ? 'F' : 'R', i);
        float x0 = c.x + P.uav_glyph * s * 0.55f, top = c.y + P.uav_glyph * s * 0.15f;
        float tw = font_->measure(lb, ls), th = font_->ascent(ls);
        // Light text on the side's dark colour reads on water, sand and hatching alike.
        Rgba plate = P.team_dark(t).with_alpha(u->alive ? 230 : 140);
        Rgba col = u->alive ? P.hud_text : P.hud_text.with_alpha(150);
        pt.rect(x0 - pad, top - pad, x0 + tw + pad, top + th + pad, plate);
        font_->append(out, x0, top + th, lb, ls, col);
        ++out.stats.unit_labels;
      }
    }
  }
}

// HUD strip, two rows: step and each side (alive, rewards); the island
// (units inside per side, holder, progress gauge). The result banner on
// the last frame sits below it, over the map.
void SceneBuilder::draw_hud(BuildPass& pass) const {
  auto& [f, cam, out, pt, s, k] = pass;  // this frame's drawing state
  const Palette& P = palette_;
  {
    const HudText ht = hud_text(f);
    const float W = float(cam.width()), hh = hud_height(cam.height());
    pt.rect(0, 0, W, hh, P.background);
    pt.rect(0, 0, W, hh, P.hud_back);
    float fs = P.hud_font * s;
    const float margin = 8.0f * s;
    // Row 1 shrinks its font when the side texts would not fit the width.
    float gap = fs * 1.2f;
    float need = font_->measure(ht.step, fs) + font_->measure(ht.side[0], fs) + font_->measure(ht.side[1], fs) +
                 2 * gap + 2 * margin;
    float fs1 = need > W ? std::max(fs * 0.6f, fs * W / need) : fs;
    float base1 = hh * 0.25f + font_->ascent(fs1) * 0.5f, base2 = hh * 0.72f + font_->ascent(fs) * 0.5f;
    float x = margin, gap1 = fs1 * 1.2f;
    x += font_->append(out, x, base1, ht.step, fs1, P.hud_text) + gap1;
    for (int t = 0; t < 2; ++t) x += font_->append(out, x, base1, ht.side[t], fs1, P.team(t)) + gap1;
    x = margin;
    x += font_->append(out, x, base2, ht.island, fs, P.hud_text) + gap;
    Rgba sc = ht.status_team >= 0 ? P.team(ht.status_team) : f.contested ? P.contested : P.hud_text;
    x += font_->append(out, x, base2, ht.status, fs, sc) + fs * 0.5f;
    if (ht.gauge >= 0) {
      const float gw = 90.0f * s, gh = font_->ascent(fs) * 1.1f, gy = base2 - gh;
      pt.rect(x - s, gy - s, x + gw + s, gy + gh + s, P.hud_text.with_alpha(160));
      pt.rect(x, gy, x + gw, gy + gh, P.background);
      pt.rect(x, gy, x + gw * std::clamp(ht.gauge, 0.0f, 1.0f), gy + gh, sc);
      char pc[16];
      std::snprintf(pc, sizeof pc, "%.0f%%", 100.0 * ht.gauge);
      x += gw + fs * 0.4f;
      x += font_->append(out, x, base2, pc, fs, sc) + gap;
    }
    if (ht.result[0]) {
      const float bs = fs * 1.5f, tw = font_->measure(ht.result, bs), pad = bs * 0.5f;
      const float bx = (W - tw) * 0.5f, by = hh + 6.0f * s;
      Rgba rc = f.winner >= 0 ? P.team(f.winner & 1) : P.hud_text;
      pt.rect(bx - pad - 2 * s, by - 2 * s, bx + tw + pad + 2 * s, by + bs * 1.4f + 2 * s, rc);
      pt.rect(bx - pad, by, bx + tw + pad, by + bs * 1.4f, P.hud_back.with_alpha(235));
      font_->append(out, bx, by + bs * 0.7f + font_->ascent(bs) * 0.5f, ht.result, bs, rc);
      ++out.stats.result_banners;
    }
  }
}

IslandPresence SceneBuilder::presence(const FrameView& f) const {
  IslandPresence p;
  if (objective_ < 0) return p;
  p.has_objective = true;
  const IslandMesh& m = islands_[size_t(objective_)];
  for (const auto& u : f.uavs)
    if (u.alive && sim::point_in_polygon(m.outline, {u.x, u.y})) ++p.inside[u.team & 1];
  return p;
}

bool SceneBuilder::shaping() const {
  const sim::RewardParams& r = scenario_.rewards;
  return r.profile == sim::RewardProfile::Mission && objective_ >= 0 && (r.approach != 0.0 || r.hold != 0.0);
}

HudText SceneBuilder::hud_text(const FrameView& f) const {
  HudText h;
  static constexpr const char* names[2] = {"RED", "BLUE"};
  if (scenario_.max_steps > 0)
    std::snprintf(h.step, sizeof h.step, "step %d/%d", f.step, scenario_.max_steps);
  else
    std::snprintf(h.step, sizeof h.step, "step %d", f.step);
  for (int t = 0; t < 2; ++t) {
    int alive = 0;
    for (int i = 0; i < f.team_size[t]; ++i) {
      const sim::UavState* u = f.uav(t, i);
      alive += (u && u->alive) ? 1 : 0;
    }
    // Without shaping the recorded rewards are the reward table's; with it,
    // "reward" is the table's part and "shaped" what the learner received.
    if (!shaping())
      std::snprintf(h.side[t], sizeof h.side[t], "%s %d/%d reward %+.1f", names[t], alive, f.team_size[t], f.score[t]);
    else if (tally_.covers(f.step))
      std::snprintf(h.side[t], sizeof h.side[t], "%s %d/%d reward %+.1f shaped %+.1f", names[t], alive,
                    f.team_size[t], tally_.unshaped(t), f.score[t]);
    else
      std::snprintf(h.side[t], sizeof h.side[t], "%s %d/%d shaped %+.1f", names[t], alive, f.team_size[t], f.score[t]);
  }
  const IslandPresence p = presence(f);
  if (!p.has_objective) {
    std::snprintf(h.island, sizeof h.island, "no objective island");
  } else {
    std::snprintf(h.island, sizeof h.island, "island: RED %d inside, BLUE %d", p.inside[0], p.inside[1]);
    const int prog = f.capture_holder >= 0 ? f.capture_holder & 1 : -1;
    if (f.captured_by >= 0) {
      std::snprintf(h.status, sizeof h.status, "captured by %s", names[f.captured_by & 1]);
      h.status_team = f.captured_by & 1;
      h.gauge = 1;
    } else if (p.inside[0] > 0 && p.inside[1] > 0) {
      // sim/world/capture.h: both inside freezes the stored progress.
      if (prog >= 0 && f.capture_progress > 0)
        std::snprintf(h.status, sizeof h.status, "contested, %s progress frozen", names[prog]);
      else
        std::snprintf(h.status, sizeof h.status, "contested");
      h.gauge = prog >= 0 ? f.capture_progress : -1;
    } else if (p.inside[0] > 0 || p.inside[1] > 0) {
      const int holder = p.inside[0] > 0 ? 0 : 1;
      h.status_team = holder;
      if (prog >= 0 && prog != holder && f.capture_progress > 0) {
        // A flip undoes the rival's stored progress first.
        std::snprintf(h.status, sizeof h.status, "held by %s, undoing %s", names[holder], names[prog]);
        h.status_team = prog;
      } else {
        std::snprintf(h.status, sizeof h.status, "held by %s", names[holder]);
      }
      h.gauge = f.capture_progress;
    } else if (prog >= 0 && f.capture_progress > 0) {
      std::snprintf(h.status, sizeof h.status, "nobody holds, %s progress decaying", names[prog]);
      h.status_team = prog;
      h.gauge = f.capture_progress;
    } else {
      std::snprintf(h.status, sizeof h.status, "nobody holds");
    }
  }
  if (f.done) {
    const char* why = f.end_reason == sim::EndReason::Capture       ? "capture"
                      : f.end_reason == sim::EndReason::Elimination ? "elimination"
                                                                    : "time limit";
    if (f.winner >= 0)
      std::snprintf(h.result, sizeof h.result, "%s wins (%s) at step %d", names[f.winner & 1], why, f.step);
    else
      std::snprintf(h.result, sizeof h.result, "draw (%s) at step %d", why, f.step);
  }
  return h;
}

}  // namespace skyisle::render
