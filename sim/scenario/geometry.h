// sim/scenario/geometry.h — island outlines and polygon checks, before anything reaches Box2D.
// Box2D 2.4's b2PolygonShape::Set silently keeps 8 points, merges close points and
// substitutes a box for degenerate input, so every polygon is validated
// here and split into convex pieces of at most 8 vertices.
#pragma once
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace skyisle::sim {

using Polygon = std::vector<Vec2>;

// Outline of an island in map coordinates, CCW. Primitives are sampled
// (ellipse: 32 vertices, rectangle: 4 corners with 3 points per edge when
// quasi > 0, triangle: isosceles with apex along +y before rotation), rotated,
// then each vertex is pushed radially by a factor in [1 - quasi, 1 + quasi]
// drawn from an Rng seeded by quasi_seed (paper 4.3 quasi shapes). Polygon
// islands return their vertices (quasi jitter applied likewise when > 0).
Polygon island_outline(const Island& island);

double signed_area(const Polygon& p);           // > 0 for CCW
bool is_simple(const Polygon& p, std::string* why = nullptr);  // no self-intersection
// Empty string when the polygon is usable (>= 3 points, simple, CCW, area > eps,
// no repeated consecutive points closer than Box2D's linear slop at our scale).
std::string polygon_problem(const Polygon& p);

// polygon_problem with the vertex it concerns, so a validator can name the JSON
// path (islands[i].vertices[k]); vertex = -1 when the problem is the whole polygon.
struct PolygonIssue {
  std::string message;   // empty = usable
  int vertex = -1;
};
PolygonIssue polygon_issue(const Polygon& p);
// is_simple that also reports the index of a vertex on the offending edge.
bool is_simple_at(const Polygon& p, std::string* why, int* vertex);
// Consecutive vertices closer than this are rejected (map units): Box2D welds
// points closer than 0.5 * b2_linearSlop (0.0025 m); 0.5 u stays above that for
// any internal scale up to 200 u per metre.
inline constexpr double kMinVertexSpacing = 0.5;

// Convex decomposition (ear clipping + Hertel-Mehlhorn merge), every piece CCW
// with 3..8 vertices. Precondition: polygon_problem(p) is empty.
std::vector<Polygon> convex_pieces(const Polygon& p);

bool point_in_polygon(const Polygon& p, Vec2 q);
// Area centroid (the vertex mean when the area is ~0): where an island's label
// and the objective's hold point belong, also for concave polygons.
Vec2 centroid(const Polygon& p);
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
// Axis-aligned bounds.
struct Aabb { Vec2 lo, hi; };
Aabb bounds(const Polygon& p);

}  // namespace skyisle::sim
