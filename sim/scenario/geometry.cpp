// sim/scenario/geometry.cpp — island outlines, polygon checks and convex decomposition.
// Everything that reaches Box2D passes through here first: b2PolygonShape::Set
// keeps at most 8 points, welds close points and silently substitutes a box for
// degenerate input in release builds, so we validate and split ourselves.
#include "sim/scenario/geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/world/random.h"

namespace skyisle::sim {

namespace {

constexpr int kEllipseVertices = 32;   // sim/scenario/geometry.h contract
constexpr int kEdgeInteriorPoints = 3; // quasi rectangle/triangle: points added per edge
constexpr int kMaxPieceVertices = 8;   // b2_maxPolygonVertices in Box2D 2.4
constexpr int kPolygonRedraws = 8;     // jitter attempts for explicit polygons

double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

// Tolerance for "zero" cross products, relative to the polygon's extent so the
// checks behave the same on a 10 u and a 1000 u island.
double area_eps(const Polygon& p) {
  Aabb b = bounds(p);
  double ext = std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
  return 1e-12 * std::max(ext * ext, 1.0);
}

// Pushes every vertex radially about `c` by a factor in [1 - q, 1 + q] (paper 4.3
// quasi shapes). Positive factors keep each vertex on its own ray from c, so a
// polygon star-shaped about c (every convex primitive about its centre) stays
// simple and CCW whatever the draw.
Polygon jitter(const Polygon& p, Vec2 c, double q, Rng& rng) {
  Polygon out;
  out.reserve(p.size());
  for (Vec2 v : p) {
    double f = 1.0 + q * (2.0 * rng.uniform_double() - 1.0);
    out.push_back(c + (v - c) * f);
  }
  return out;
}

// Adds `k` evenly spaced points inside every edge, so radial jitter bends the
// straight sides of a rectangle/triangle as in the paper's quasi shapes.
Polygon subdivide(const Polygon& p, int k) {
  Polygon out;
  out.reserve(p.size() * size_t(k + 1));
  for (size_t i = 0; i < p.size(); ++i) {
    Vec2 a = p[i];
    Vec2 b = p[(i + 1) % p.size()];
    out.push_back(a);
    for (int j = 1; j <= k; ++j) out.push_back(a + (b - a) * (double(j) / double(k + 1)));
  }
  return out;
}

Vec2 area_centroid(const Polygon& p) {
  double a = 0.0;
  Vec2 c{0.0, 0.0};
  for (size_t i = 0; i < p.size(); ++i) {
    Vec2 u = p[i];
    Vec2 v = p[(i + 1) % p.size()];
    double w = cross(u, v);
    a += w;
    c = c + (u + v) * w;
  }
  if (std::abs(a) < 1e-300) {  // degenerate: fall back to the vertex mean
    Vec2 m{0.0, 0.0};
    for (Vec2 v : p) m = m + v;
    return p.empty() ? m : m * (1.0 / double(p.size()));
  }
  return c * (1.0 / (3.0 * a));
}

std::string fmt_point(Vec2 v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", v.x, v.y);
  return buf;
}

bool is_convex_ccw(const Polygon& p, double eps) {
  size_t n = p.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i)
    if (orient(p[i], p[(i + 1) % n], p[(i + 2) % n]) <= eps) return false;
  return true;
}

bool point_in_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 q, bool include_boundary) {
  double d1 = orient(a, b, q), d2 = orient(b, c, q), d3 = orient(c, a, q);
  if (include_boundary) return d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0;
  return d1 > 0.0 && d2 > 0.0 && d3 > 0.0;
}

// Ear clipping (Meisters 1975) over indices into `p` (CCW, simple, no collinear
// vertices). Returns triangles as index triples, CCW.
std::vector<std::vector<int>> ear_clip(const Polygon& p, double eps) {
  std::vector<int> idx(p.size());
  for (size_t i = 0; i < p.size(); ++i) idx[i] = int(i);
  std::vector<std::vector<int>> tris;
  tris.reserve(p.size());
  while (idx.size() > 3) {
    size_t m = idx.size();
    int chosen = -1;
    // Pass 0 rejects ears touching any other vertex; pass 1 only strictly-inside
    // ones; pass 2 takes any convex corner (only reached through rounding).
    for (int pass = 0; pass < 3 && chosen < 0; ++pass) {
      for (size_t i = 0; i < m && chosen < 0; ++i) {
        Vec2 a = p[size_t(idx[(i + m - 1) % m])], b = p[size_t(idx[i])], c = p[size_t(idx[(i + 1) % m])];
        if (orient(a, b, c) <= eps) continue;  // reflex or flat corner
        bool blocked = false;
        if (pass < 2) {
          for (size_t j = 0; j < m && !blocked; ++j) {
            if (j == i || j == (i + m - 1) % m || j == (i + 1) % m) continue;
            blocked = point_in_triangle(a, b, c, p[size_t(idx[j])], pass == 0);
          }
        }
        if (!blocked) chosen = int(i);
      }
    }
    if (chosen < 0) chosen = 0;  // fully degenerate remainder: keep going, never loop forever
    size_t i = size_t(chosen);
    tris.push_back({idx[(i + m - 1) % m], idx[i], idx[(i + 1) % m]});
    idx.erase(idx.begin() + long(i));
  }
  if (idx.size() == 3) tris.push_back(idx);
  return tris;
}

// Hertel-Mehlhorn: remove a diagonal between two pieces whenever the union stays
// strictly convex and within Box2D's 8 vertices. The cap is enforced at every
// merge, so no piece ever needs splitting afterwards.
void merge_pieces(const Polygon& p, std::vector<std::vector<int>>& pieces, double eps) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t a = 0; a < pieces.size() && !merged; ++a) {
      for (size_t b = a + 1; b < pieces.size() && !merged; ++b) {
        const auto& A = pieces[a];
        const auto& B = pieces[b];
        if (A.size() + B.size() - 2 > size_t(kMaxPieceVertices)) continue;
        // Find edge u->v in A that appears as v->u in B (a shared diagonal).
        for (size_t i = 0; i < A.size() && !merged; ++i) {
          int u = A[i], v = A[(i + 1) % A.size()];
          for (size_t j = 0; j < B.size(); ++j) {
            if (B[j] != v || B[(j + 1) % B.size()] != u) continue;
            // Walk A from v round to u, then B from u (exclusive) round to v (exclusive).
            std::vector<int> cand;
            cand.reserve(A.size() + B.size() - 2);
            for (size_t k = 0; k < A.size(); ++k) cand.push_back(A[(i + 1 + k) % A.size()]);
            for (size_t k = 2; k < B.size(); ++k) cand.push_back(B[(j + k) % B.size()]);
            Polygon poly;
            poly.reserve(cand.size());
            for (int id : cand) poly.push_back(p[size_t(id)]);
            if (is_convex_ccw(poly, eps)) {
              pieces[a] = std::move(cand);
              pieces.erase(pieces.begin() + long(b));
              merged = true;
            }
            break;
          }
        }
      }
    }
  }
}

}  // namespace

Polygon island_outline(const Island& island) {
  const double hw = island.size.x * 0.5, hh = island.size.y * 0.5;
  const bool jittered = island.quasi > 0.0;
  Polygon local;
  switch (island.shape) {
    case IslandShape::Ellipse:
      local.reserve(kEllipseVertices);
      for (int k = 0; k < kEllipseVertices; ++k) {
        double t = 2.0 * kPi * double(k) / double(kEllipseVertices);
        local.push_back({hw * std::cos(t), hh * std::sin(t)});
      }
      break;
    case IslandShape::Rectangle:
      local = {{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}};
      if (jittered) local = subdivide(local, kEdgeInteriorPoints);
      break;
    case IslandShape::Triangle:
      // Isosceles, apex on +y; the centre is the middle of the bounding box, which
      // lies inside the triangle so the radial jitter keeps it simple.
      local = {{-hw, -hh}, {hw, -hh}, {0.0, hh}};
      if (jittered) local = subdivide(local, kEdgeInteriorPoints);
      break;
    case IslandShape::Polygon: {
      if (!jittered || island.vertices.size() < 3) return island.vertices;
      // An explicit polygon need not be star-shaped about its centroid, so a draw
      // may fold it: re-draw with halved amplitude until it is still valid, and
      // keep the exact vertices if no draw is (deterministic: same seed, same tries).
      Rng rng(island.quasi_seed);
      Vec2 c = area_centroid(island.vertices);
      double q = island.quasi;
      for (int attempt = 0; attempt < kPolygonRedraws; ++attempt, q *= 0.5) {
        Polygon out = jitter(island.vertices, c, q, rng);
        if (polygon_problem(out).empty()) return out;
      }
      return island.vertices;
    }
  }
  const double cs = std::cos(island.rotation), sn = std::sin(island.rotation);
  Polygon world;
  world.reserve(local.size());
  for (Vec2 v : local) world.push_back({island.center.x + cs * v.x - sn * v.y, island.center.y + sn * v.x + cs * v.y});
  if (!jittered) return world;
  Rng rng(island.quasi_seed);
  return jitter(world, island.center, std::min(island.quasi, 0.95), rng);
}

double signed_area(const Polygon& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  int o1 = sign_of(orient(a, b, c)), o2 = sign_of(orient(a, b, d));
  int o3 = sign_of(orient(c, d, a)), o4 = sign_of(orient(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // proper crossing
  // Touching or collinear overlap: some endpoint lies on the other segment.
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

PolygonIssue polygon_issue(const Polygon& p) {
  const size_t n = p.size();
  if (n < 3) return {"polygon needs at least 3 vertices, got " + std::to_string(n), -1};
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y)) return {"vertex is not a finite number", int(i)};
  for (size_t i = 0; i < n; ++i) {
    size_t j = (i + 1) % n;
    if (length(p[j] - p[i]) < kMinVertexSpacing) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "vertex %zu is %.3g u from vertex %zu (minimum %.3g u; Box2D would merge them)",
                    j, length(p[j] - p[i]), i, kMinVertexSpacing);
      return {buf, int(j)};
    }
  }
  std::string why;
  int at = -1;
  if (!is_simple_at(p, &why, &at)) return {"polygon self-intersects " + why, at};
  double a = signed_area(p);
  if (std::abs(a) <= area_eps(p) * 1e3) return {"polygon has zero area", -1};
  if (a < 0.0) return {"vertices are clockwise; list them counter-clockwise", -1};
  return {};
}

bool is_simple_at(const Polygon& p, std::string* why, int* vertex) {
  const size_t n = p.size();
  if (n < 3) {
    if (why) *why = "with fewer than 3 vertices";
    if (vertex) *vertex = -1;
    return false;
  }
  auto edge_name = [&](size_t i) {
    return "edge " + std::to_string(i) + " (vertices " + std::to_string(i) + "-" + std::to_string((i + 1) % n) + ")";
  };
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = p[i], b = p[(i + 1) % n];
    // Adjacent edge folding back onto this one (a spike): the only way two
    // edges sharing a vertex can overlap.
    Vec2 c = p[(i + 2) % n];
    if (orient(a, b, c) == 0.0 && dot(b - a, c - b) < 0.0) {
      if (why) *why = "at " + fmt_point(b) + ": " + edge_name(i) + " folds back onto " + edge_name((i + 1) % n);
      if (vertex) *vertex = int((i + 1) % n);
      return false;
    }
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // edges n-1 and 0 share vertex 0
      Vec2 d0 = p[j], d1 = p[(j + 1) % n];
      if (!segments_intersect(a, b, d0, d1)) continue;
      Vec2 x = a;
      double den = cross(b - a, d1 - d0);
      if (den != 0.0) {
        double t = cross(d0 - a, d1 - d0) / den;
        x = a + (b - a) * t;
      } else if (on_segment(a, b, d0)) {
        x = d0;
      } else if (on_segment(a, b, d1)) {
        x = d1;
      }
      if (why) *why = "at " + fmt_point(x) + ": " + edge_name(i) + " crosses " + edge_name(j);
      if (vertex) *vertex = int(j);
      return false;
    }
  }
  return true;
}

bool is_simple(const Polygon& p, std::string* why) { return is_simple_at(p, why, nullptr); }

std::string polygon_problem(const Polygon& p) { return polygon_issue(p).message; }

std::vector<Polygon> convex_pieces(const Polygon& input) {
  if (input.size() < 3) return {};
  Polygon p = input;
  if (signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
  const double eps = area_eps(p);
  // Drop flat (collinear) vertices: they change nothing in the shape but would
  // give zero-area ears and pieces Box2D rejects.
  for (bool changed = true; changed && p.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < p.size() && p.size() > 3; ++i) {
      size_t n = p.size();
      Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
      if (std::abs(orient(a, b, c)) <= eps * 1e3 && dot(b - a, c - b) > 0.0) {
        p.erase(p.begin() + long(i));
        changed = true;
        break;
      }
    }
  }
  std::vector<std::vector<int>> pieces;
  if (is_convex_ccw(p, eps) && p.size() <= size_t(kMaxPieceVertices)) {
    return {p};
  }
  pieces = ear_clip(p, eps);
  merge_pieces(p, pieces, eps);
  std::vector<Polygon> out;
  out.reserve(pieces.size());
  for (const auto& piece : pieces) {
    Polygon poly;
    poly.reserve(piece.size());
    for (int id : piece) poly.push_back(p[size_t(id)]);
    if (std::abs(signed_area(poly)) <= eps) continue;  // rounding sliver: nothing to collide with
    out.push_back(std::move(poly));
  }
  return out;
}

Vec2 centroid(const Polygon& p) { return area_centroid(p); }

bool point_in_polygon(const Polygon& p, Vec2 q) {
  // Crossing number (W. R. Franklin's PNPOLY); points exactly on an edge may go
  // either way, which is fine for capture-zone and overfly queries.
  bool inside = false;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i].y > q.y) != (p[j].y > q.y)) {
      double x = p[j].x + (q.y - p[j].y) * (p[i].x - p[j].x) / (p[i].y - p[j].y);
      if (q.x < x) inside = !inside;
    }
  }
  return inside;
}

Aabb bounds(const Polygon& p) {
  if (p.empty()) return {{0.0, 0.0}, {0.0, 0.0}};
  Aabb b{p[0], p[0]};
  for (Vec2 v : p) {
    b.lo.x = std::min(b.lo.x, v.x);
    b.lo.y = std::min(b.lo.y, v.y);
    b.hi.x = std::max(b.hi.x, v.x);
    b.hi.y = std::max(b.hi.y, v.y);
  }
  return b;
}

}  // namespace skyisle::sim
