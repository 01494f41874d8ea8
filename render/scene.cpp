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

#include "sim/geometry.h"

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
  v.done = w.done();
  v.winner = w.winner;
  v.end_reason = w.end_reason;
  return v;
}

FrameView view_of(const sim::RecordingFrame& f, const int team_size[2], const double score[2]) {
  FrameView v = common_view(f, team_size);
  v.score[0] = score[0];
  v.score[1] = score[1];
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
    : scenario_(scenario), palette_(palette), font_(&font) {
  islands_.reserve(scenario.islands.size());
  for (const auto& isl : scenario.islands) {
    IslandMesh m;
    m.outline = sim::island_outline(isl);
    m.triangles = tessellate_polygon(m.outline);
    m.objective = isl.objective;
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

void SceneBuilder::build(const FrameView& f, const Camera& cam, DrawList& out) const {
  const Palette& P = palette_;
  // The clear colour is the water: the map area, most of the frame, then costs
  // no fill (llvmpipe is fill-bound at 1280x720); the margins are painted instead.
  out.reset(cam.width(), cam.height(), P.water);
  if (out.vertices.capacity() < 60000) out.vertices.reserve(60000);
  Painter pt{out};
  const float s = ui_scale(cam.height());
  const double k = cam.scale();
  auto px = [&](double x, double y) { return cam.to_pixel({x, y}); };
  const int K = scenario_.ew.frequencies;

  // 1. Water, grid, border.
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

  // 2. Islands (filled, outlined) and the objective's capture ring (sim/capture.h).
  for (const IslandMesh& m : islands_) {
    Rgba fill = m.objective ? P.objective_fill : P.island_fill;
    if (m.objective && f.captured_by >= 0) fill = P.team(f.captured_by);
    uint32_t fc = fill.packed();
    for (size_t i = 0; i + 2 < m.triangles.size(); i += 3)
      pt.tri(cam.to_pixel(m.triangles[i]), cam.to_pixel(m.triangles[i + 1]),
             cam.to_pixel(m.triangles[i + 2]), fc);
    ++out.stats.island_fills;
    Rgba oc = m.objective ? P.objective_outline : P.island_outline;
    for (size_t i = 0; i < m.outline.size(); ++i)
      pt.line(cam.to_pixel(m.outline[i]), cam.to_pixel(m.outline[(i + 1) % m.outline.size()]),
              P.line_width * s, oc);
    if (m.objective) {
      PixelPoint c = cam.to_pixel(m.centroid);
      float r = float(m.radius * k) + P.capture_ring_margin * s, w = P.capture_ring_width * s;
      pt.circle(c, r, w, P.capture_track);
      float prog = std::clamp(f.captured_by >= 0 ? 1.0f : f.capture_progress, 0.0f, 1.0f);
      int holder = f.captured_by >= 0 ? f.captured_by : f.capture_holder;
      // Progress sweeps clockwise from 12 o'clock (pixel angle -pi/2, positive = clockwise).
      if (holder >= 0 && prog > 0) pt.arc(c, r, w, -kTau / 4, kTau * prog, P.team(holder));
      if (f.contested) pt.circle(c, r + w, 1.5f * s, P.contested);
      ++out.stats.capture_rings;
    }
  }

  // 3. Radar circles (faint) and jam sectors (MaCA EW: range and half-angle from the scenario).
  for (const auto& u : f.uavs) {
    if (!u.alive) continue;
    PixelPoint c = px(u.x, u.y);
    if (u.radar > 0 && u.radar_range > 0) {
      float r = float(u.radar_range * k);
      Rgba col = P.radar(u.team & 1);
      pt.disc(c, r, col.with_alpha(uint8_t(col.a / 3)));
      pt.circle(c, r, P.radar_outline * s, col);
      ++out.stats.radar_circles;
    }
    if (scenario_.ew.enabled && u.type == sim::UavType::Fighter && u.jammer > 0) {
      bool barrage = u.jammer > K;
      float half = float(scenario_.ew.jam_sector);
      pt.sector(c, float(scenario_.ew.jam_range * k), pixel_angle(u.heading) - half, 2 * half,
                barrage ? P.jam_barrage : P.jam_spot);
      ++out.stats.jam_sectors;
    }
  }

  // 4. Trails (oldest faintest).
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

  // 5. Detection links: detector -> detected enemy inside its (jammed) radar range
  //    and in the team picture (sim/sensing.h).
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

  // 6. Shots and hits of this step (events, sim/world.h).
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

  // 7. Kill markers where destroyed units fell.
  for (const auto& u : f.uavs) {
    if (u.alive) continue;
    PixelPoint c = px(u.x, u.y);
    float h = P.kill_marker_size * s * 0.5f, w = 2.0f * s;
    pt.line({c.x - h, c.y - h}, {c.x + h, c.y + h}, w + 2 * s, P.team_dark(u.team & 1));
    pt.line({c.x - h, c.y + h}, {c.x + h, c.y - h}, w + 2 * s, P.team_dark(u.team & 1));
    pt.line({c.x - h, c.y - h}, {c.x + h, c.y + h}, w, P.kill_marker);
    pt.line({c.x - h, c.y + h}, {c.x + h, c.y - h}, w, P.kill_marker);
    ++out.stats.kill_markers;
  }

  // 8. UAV glyphs (fighter = notched arrow, recon = diamond with a hub) and HP bars.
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

  // 9. HUD strip: step, alive per side, score (sum of episode rewards), capture.
  {
    float hh = hud_height(cam.height()), fs = P.hud_font * s;
    pt.rect(0, 0, float(cam.width()), hh, P.background);
    pt.rect(0, 0, float(cam.width()), hh, P.hud_back);
    float base = hh * 0.5f + font_->ascent(fs) * 0.5f, x = 8.0f * s, gap = fs * 1.2f;
    char buf[96];
    if (scenario_.max_steps > 0)
      std::snprintf(buf, sizeof buf, "step %d/%d", f.step, scenario_.max_steps);
    else
      std::snprintf(buf, sizeof buf, "step %d", f.step);
    x += font_->append(out, x, base, buf, fs, P.hud_text) + gap;
    const char* names[2] = {"RED", "BLUE"};
    for (int t = 0; t < 2; ++t) {
      int alive = 0;
      for (int i = 0; i < f.team_size[t]; ++i) {
        const sim::UavState* u = f.uav(t, i);
        alive += (u && u->alive) ? 1 : 0;
      }
      std::snprintf(buf, sizeof buf, "%s %d/%d %+.1f", names[t], alive, f.team_size[t], f.score[t]);
      x += font_->append(out, x, base, buf, fs, P.team(t)) + gap;
    }
    Rgba cc = P.hud_text;
    if (f.captured_by >= 0) {
      std::snprintf(buf, sizeof buf, "captured by %s", names[f.captured_by & 1]);
      cc = P.team(f.captured_by & 1);
    } else if (f.contested) {
      std::snprintf(buf, sizeof buf, "contested %.0f%%", 100.0 * f.capture_progress);
      cc = P.contested;
    } else if (f.capture_holder >= 0 && f.capture_progress > 0) {
      std::snprintf(buf, sizeof buf, "capture %s %.0f%%", names[f.capture_holder & 1],
                    100.0 * f.capture_progress);
      cc = P.team(f.capture_holder & 1);
    } else {
      std::snprintf(buf, sizeof buf, "capture -");
    }
    x += font_->append(out, x, base, buf, fs, cc) + gap;
    if (f.done) {
      const char* why = f.end_reason == sim::EndReason::Capture       ? "capture"
                        : f.end_reason == sim::EndReason::Elimination ? "elimination"
                                                                      : "time limit";
      if (f.winner >= 0)
        std::snprintf(buf, sizeof buf, "%s wins (%s)", names[f.winner & 1], why);
      else
        std::snprintf(buf, sizeof buf, "draw (%s)", why);
      font_->append(out, x, base, buf, fs, f.winner >= 0 ? P.team(f.winner & 1) : P.hud_text);
    }
  }
}

}  // namespace skyisle::render
