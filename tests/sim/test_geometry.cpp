// tests/sim/test_geometry.cpp — island outlines, polygon checks, convex pieces.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/scenario/geometry.h"

namespace skyisle::sim {
namespace {

Island primitive(IslandShape shape, Vec2 size, double quasi = 0.0, uint64_t seed = 1, double rot = 0.0) {
  Island is;
  is.shape = shape;
  is.center = {400.0, 250.0};
  is.size = size;
  is.quasi = quasi;
  is.quasi_seed = seed;
  is.rotation = rot;
  return is;
}

double pieces_area(const std::vector<Polygon>& pieces) {
  double a = 0.0;
  for (const auto& p : pieces) a += signed_area(p);
  return a;
}

void expect_valid_pieces(const Polygon& poly) {
  auto pieces = convex_pieces(poly);
  ASSERT_FALSE(pieces.empty());
  for (const auto& piece : pieces) {
    EXPECT_GE(piece.size(), 3u);
    EXPECT_LE(piece.size(), 8u);
    EXPECT_GT(signed_area(piece), 0.0);
    for (size_t i = 0; i < piece.size(); ++i) {
      Vec2 a = piece[i], b = piece[(i + 1) % piece.size()], c = piece[(i + 2) % piece.size()];
      EXPECT_GT(cross(b - a, c - b), 0.0) << "piece not strictly convex";
    }
  }
  EXPECT_NEAR(pieces_area(pieces), signed_area(poly), 1e-6 * std::abs(signed_area(poly)));
}

TEST(Geometry, SignedAreaOfSquareAndOrientation) {
  Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_DOUBLE_EQ(signed_area(sq), 100.0);
  Polygon cw(sq.rbegin(), sq.rend());
  EXPECT_DOUBLE_EQ(signed_area(cw), -100.0);
}

TEST(Geometry, RectangleOutlineHasExactArea) {
  Polygon r = island_outline(primitive(IslandShape::Rectangle, {160, 100}));
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(signed_area(r), 16000.0, 1e-9);
  Aabb b = bounds(r);
  EXPECT_NEAR(b.lo.x, 320.0, 1e-12);
  EXPECT_NEAR(b.hi.x, 480.0, 1e-12);
  EXPECT_NEAR(b.lo.y, 200.0, 1e-12);
  EXPECT_NEAR(b.hi.y, 300.0, 1e-12);
}

TEST(Geometry, EllipseOutlineHas32VerticesAndNearEllipseArea) {
  Polygon e = island_outline(primitive(IslandShape::Ellipse, {160, 100}));
  ASSERT_EQ(e.size(), 32u);
  // Inscribed 32-gon of an ellipse: area = (n/2) a b sin(2 pi / n).
  double expected = 16.0 * 80.0 * 50.0 * std::sin(2.0 * kPi / 32.0);
  EXPECT_NEAR(signed_area(e), expected, 1e-6);
  EXPECT_NEAR(signed_area(e) / (kPi * 80.0 * 50.0), 0.9936, 1e-3);
  EXPECT_EQ(polygon_problem(e), "");
}

TEST(Geometry, TriangleOutlineIsIsoscelesWithApexUp) {
  Polygon t = island_outline(primitive(IslandShape::Triangle, {120, 90}));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(signed_area(t), 0.5 * 120 * 90, 1e-9);
  EXPECT_NEAR(t[2].x, 400.0, 1e-12);
  EXPECT_NEAR(t[2].y, 295.0, 1e-12);
  EXPECT_NEAR(length(t[2] - t[0]), length(t[2] - t[1]), 1e-12);
}

TEST(Geometry, RotationBy90DegreesSwapsExtent) {
  Polygon r = island_outline(primitive(IslandShape::Rectangle, {160, 100}, 0.0, 1, kPi / 2));
  Aabb b = bounds(r);
  EXPECT_NEAR(b.hi.x - b.lo.x, 100.0, 1e-9);
  EXPECT_NEAR(b.hi.y - b.lo.y, 160.0, 1e-9);
  EXPECT_NEAR(signed_area(r), 16000.0, 1e-9);
}

TEST(Geometry, QuasiOutlinesAreDeterministicAndDifferAcrossSeeds) {
  for (IslandShape s : {IslandShape::Ellipse, IslandShape::Rectangle, IslandShape::Triangle}) {
    Polygon a = island_outline(primitive(s, {160, 100}, 0.2, 7));
    Polygon b = island_outline(primitive(s, {160, 100}, 0.2, 7));
    Polygon c = island_outline(primitive(s, {160, 100}, 0.2, 8));
    EXPECT_EQ(a, b);
    ASSERT_EQ(a.size(), c.size());
    EXPECT_NE(a, c);
  }
  // Rectangles and triangles get 3 extra points per edge so the sides bend.
  EXPECT_EQ(island_outline(primitive(IslandShape::Rectangle, {160, 100}, 0.2)).size(), 16u);
  EXPECT_EQ(island_outline(primitive(IslandShape::Triangle, {160, 100}, 0.2)).size(), 12u);
}

TEST(Geometry, QuasiJitterStaysWithinRadialBoundsAndValid) {
  const double q = 0.3;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    for (IslandShape s : {IslandShape::Ellipse, IslandShape::Rectangle, IslandShape::Triangle}) {
      Island is = primitive(s, {160, 100}, q, seed, 0.1 * double(seed));
      Polygon j = island_outline(is);
      Island flat = is;
      flat.quasi = 0.0;
      ASSERT_EQ(polygon_problem(j), "") << "seed " << seed;
      // Each jittered vertex is within (1 +- q) of the corresponding base radius.
      Polygon base = island_outline(flat);
      if (s == IslandShape::Ellipse) {
        for (size_t k = 0; k < j.size(); ++k) {
          double r0 = length(base[k] - is.center), r1 = length(j[k] - is.center);
          EXPECT_GE(r1, (1 - q) * r0 - 1e-9);
          EXPECT_LE(r1, (1 + q) * r0 + 1e-9);
        }
      }
      expect_valid_pieces(j);
    }
  }
}

TEST(Geometry, PolygonProblemsAreNamed) {
  EXPECT_NE(polygon_problem({{0, 0}, {1, 0}}).find("at least 3 vertices, got 2"), std::string::npos);
  // Bow tie: edges 1 and 3 cross at (5, 5).
  Polygon bow{{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  PolygonIssue bi = polygon_issue(bow);
  EXPECT_NE(bi.message.find("self-intersects at (5, 5)"), std::string::npos) << bi.message;
  EXPECT_NE(bi.message.find("edge 0"), std::string::npos) << bi.message;
  EXPECT_NE(bi.message.find("edge 2"), std::string::npos) << bi.message;
  EXPECT_EQ(bi.vertex, 2);
  Polygon cw{{0, 0}, {0, 10}, {10, 10}, {10, 0}};
  EXPECT_NE(polygon_problem(cw).find("clockwise"), std::string::npos);
  Polygon dup{{0, 0}, {10, 0}, {10, 0.1}, {10, 10}};
  PolygonIssue di = polygon_issue(dup);
  EXPECT_NE(di.message.find("Box2D would merge"), std::string::npos) << di.message;
  EXPECT_EQ(di.vertex, 2);
  Polygon spike{{0, 0}, {10, 0}, {5, 0}, {5, 5}};
  EXPECT_NE(polygon_problem(spike).find("folds back"), std::string::npos) << polygon_problem(spike);
  Polygon ok{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_EQ(polygon_problem(ok), "");
  Polygon nan_pt{{0, 0}, {10, 0}, {std::nan(""), 10}};
  EXPECT_NE(polygon_problem(nan_pt).find("finite"), std::string::npos);
}

TEST(Geometry, SegmentsIntersect) {
  EXPECT_TRUE(segments_intersect({0, 0}, {10, 10}, {0, 10}, {10, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 1}, {2, 2}, {3, 3}));  // collinear, apart
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 2}, {1, 1}, {3, 3}));   // collinear overlap
  EXPECT_TRUE(segments_intersect({0, 0}, {10, 0}, {5, 0}, {5, 5}));  // T touch
  EXPECT_FALSE(segments_intersect({0, 0}, {10, 0}, {0, 1}, {10, 1}));
}

TEST(Geometry, LShapeDecomposesIntoConvexPiecesWithSameArea) {
  // L of area 10*4 + 4*6 = 64.
  Polygon L{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  ASSERT_EQ(polygon_problem(L), "");
  EXPECT_DOUBLE_EQ(signed_area(L), 64.0);
  auto pieces = convex_pieces(L);
  EXPECT_EQ(pieces.size(), 2u);  // one reflex vertex: Hertel-Mehlhorn gives 2 pieces
  expect_valid_pieces(L);
}

TEST(Geometry, UShapeAndCombDecompose) {
  Polygon U{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}};
  EXPECT_DOUBLE_EQ(signed_area(U), 900.0 - 200.0);
  expect_valid_pieces(U);
  EXPECT_LE(convex_pieces(U).size(), 4u);  // Hertel-Mehlhorn: at most 4x optimal (3 here)
  // Comb with 6 teeth, 26 vertices.
  Polygon comb{{0, 0}, {60, 0}};
  for (int t = 5; t >= 0; --t) {
    double x = 10.0 * t;
    comb.push_back({x + 10, 20});
    comb.push_back({x + 5, 20});
    comb.push_back({x + 5, 5});
    comb.push_back({x, 5});
  }
  ASSERT_EQ(comb.size(), 26u);
  ASSERT_EQ(polygon_problem(comb), "") << polygon_problem(comb);
  expect_valid_pieces(comb);
}

TEST(Geometry, LargeConvexPolygonIsSplitIntoAtMost8Vertices) {
  Polygon e = island_outline(primitive(IslandShape::Ellipse, {300, 200}));
  auto pieces = convex_pieces(e);
  EXPECT_GE(pieces.size(), 5u);  // 32 vertices need >= ceil(30/6) = 5 pieces of <= 8
  expect_valid_pieces(e);
}

TEST(Geometry, CollinearVerticesAreDroppedBeforeDecomposition) {
  Polygon sq{{0, 0}, {5, 0}, {10, 0}, {10, 5}, {10, 10}, {5, 10}, {0, 10}, {0, 5}};
  auto pieces = convex_pieces(sq);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(pieces[0]), 100.0);
}

TEST(Geometry, PointInPolygon) {
  Polygon L{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  EXPECT_TRUE(point_in_polygon(L, {2, 2}));
  EXPECT_TRUE(point_in_polygon(L, {8, 2}));
  EXPECT_TRUE(point_in_polygon(L, {2, 8}));
  EXPECT_FALSE(point_in_polygon(L, {8, 8}));  // the notch
  EXPECT_FALSE(point_in_polygon(L, {-1, 5}));
  EXPECT_FALSE(point_in_polygon(L, {11, 2}));
  EXPECT_FALSE(point_in_polygon({}, {0, 0}));
  Polygon e = island_outline(primitive(IslandShape::Ellipse, {160, 100}));
  EXPECT_TRUE(point_in_polygon(e, {400, 250}));
  EXPECT_TRUE(point_in_polygon(e, {475, 250}));
  EXPECT_FALSE(point_in_polygon(e, {475, 290}));
}

TEST(Geometry, JitteredExplicitPolygonStaysValid) {
  Island is;
  is.shape = IslandShape::Polygon;
  is.vertices = {{100, 100}, {200, 100}, {200, 140}, {140, 140}, {140, 200}, {100, 200}};
  is.quasi = 0.3;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    is.quasi_seed = seed;
    Polygon p = island_outline(is);
    ASSERT_EQ(p.size(), is.vertices.size());
    EXPECT_EQ(polygon_problem(p), "") << seed;
  }
  is.quasi = 0.0;
  EXPECT_EQ(island_outline(is), is.vertices);
}

}  // namespace
}  // namespace skyisle::sim
