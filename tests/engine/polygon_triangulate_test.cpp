#include "engine/polygon_triangulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace penumbra {
namespace {

std::vector<Vec3> xy(std::initializer_list<Vec2> points) {
  std::vector<Vec3> out;
  for (const Vec2& p : points) out.emplace_back(p.x, p.y, 0.0f);
  return out;
}

double signedAreaZ(const std::vector<Vec3>& v, const TriangleIndices& t) {
  const Vec3 a = v[t[0]], b = v[t[1]], c = v[t[2]];
  return 0.5 * double((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

bool triangleContains(const std::vector<Vec3>& v, const TriangleIndices& t, Vec2 p) {
  const auto side = [&](int i, int j) {
    const Vec3 a = v[t[std::size_t(i)]], b = v[t[std::size_t(j)]];
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
  };
  return side(0, 1) > 0 && side(1, 2) > 0 && side(2, 0) > 0;
}

TEST(PolygonTriangulate, NewellNormalIsTwiceTheVectorArea) {
  const DVec3 n = newellNormal(xy({{0, 0}, {2, 0}, {2, 3}, {0, 3}}));
  EXPECT_DOUBLE_EQ(n.x, 0.0);
  EXPECT_DOUBLE_EQ(n.y, 0.0);
  EXPECT_DOUBLE_EQ(n.z, 12.0);  // 2 x 3 rectangle, counter-clockwise from +z
  EXPECT_DOUBLE_EQ(polygonArea(xy({{0, 0}, {2, 0}, {2, 3}, {0, 3}})), 6.0);
}

TEST(PolygonTriangulate, PlanarPolygonHasZeroNonPlanarity) {
  const std::vector<Vec3> tilted = {{0, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 0}};  // in the plane z = x
  EXPECT_NEAR(nonPlanarity(tilted), 0.0, 1e-7);
  EXPECT_NEAR(distanceFromFirstCornerPlane(tilted), 0.0, 1e-7);
}

TEST(PolygonTriangulate, TwistedQuadNonPlanarity) {
  // Corners alternately h above and below z = 0: the best-fit plane is z = 0
  // (Newell's normal is exactly +z by symmetry), so every vertex is h off it.
  // The plane through the first three has normal (-2h, 2h, 1), and the fourth
  // vertex sits 4h / sqrt(1 + 8 h^2) above it.
  const float h = 0.01f;
  const std::vector<Vec3> quad = {{0, 0, -h}, {1, 0, h}, {1, 1, -h}, {0, 1, h}};
  EXPECT_NEAR(nonPlanarity(quad), h, 1e-7);
  EXPECT_NEAR(distanceFromFirstCornerPlane(quad), 4.0 * h / std::sqrt(1.0 + 8.0 * h * h), 1e-7);
}

TEST(PolygonTriangulate, CornellRedWallIsNonPlanarByThreeMillimetres) {
  // The published red wall: its last vertex is 3.2 mm off the plane of the
  // first three (0.8 mm from the best-fit plane, a symmetric twist).
  const std::vector<Vec3> wall = {{552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556, 548.8f, 559.2f}, {556, 548.8f, 0}};
  EXPECT_NEAR(distanceFromFirstCornerPlane(wall), 3.1997, 1e-3);
  EXPECT_NEAR(nonPlanarity(wall), 0.79997, 1e-3);
}

TEST(PolygonTriangulate, SquareGivesTwoCounterClockwiseTriangles) {
  const std::vector<Vec3> square = xy({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const auto triangles = triangulatePolygon(square);
  ASSERT_EQ(triangles.size(), 2u);
  double area = 0.0;
  for (const auto& t : triangles) {
    EXPECT_GT(signedAreaZ(square, t), 0.0);
    area += signedAreaZ(square, t);
  }
  EXPECT_NEAR(area, 1.0, 1e-9);
}

TEST(PolygonTriangulate, ConcaveLShapeStaysInside) {
  // An L of area 3 whose notch is the unit square [1,2] x [1,2].
  const std::vector<Vec3> l = xy({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  const auto triangles = triangulatePolygon(l);
  ASSERT_EQ(triangles.size(), 4u);
  double area = 0.0;
  for (const auto& t : triangles) {
    EXPECT_GT(signedAreaZ(l, t), 0.0);
    EXPECT_FALSE(triangleContains(l, t, {1.5f, 1.5f})) << "a triangle covers the notch";
    area += signedAreaZ(l, t);
  }
  EXPECT_NEAR(area, 3.0, 1e-9);
}

TEST(PolygonTriangulate, ClockwisePolygonKeepsItsWinding) {
  // Seen from +z this runs clockwise: its front faces -z, and so must every triangle.
  const std::vector<Vec3> square = xy({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  const auto triangles = triangulatePolygon(square);
  ASSERT_EQ(triangles.size(), 2u);
  for (const auto& t : triangles) EXPECT_LT(signedAreaZ(square, t), 0.0);
}

TEST(PolygonTriangulate, CollinearVertexMakesNoSliver) {
  const std::vector<Vec3> square = xy({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}});
  const auto triangles = triangulatePolygon(square);
  ASSERT_EQ(triangles.size(), 3u);
  double area = 0.0;
  for (const auto& t : triangles) {
    EXPECT_GT(signedAreaZ(square, t), 1e-3);
    area += signedAreaZ(square, t);
  }
  EXPECT_NEAR(area, 4.0, 1e-9);
}

TEST(PolygonTriangulate, DegeneratePolygonGivesNothing) {
  const std::vector<Vec3> line = xy({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  EXPECT_TRUE(isDegeneratePolygon(line));
  EXPECT_TRUE(triangulatePolygon(line).empty());
  EXPECT_TRUE(isDegeneratePolygon(xy({{0, 0}, {1, 1}})));
}

TEST(PolygonTriangulate, NonPlanarQuadSplitsAlongADiagonal) {
  const std::vector<Vec3> quad = {{0, 0, 0}, {1, 0, 0.2f}, {1, 1, 0}, {0, 1, 0.2f}};
  const auto triangles = triangulatePolygon(quad);
  ASSERT_EQ(triangles.size(), 2u);
  std::set<std::uint32_t> used;
  for (const auto& t : triangles) {
    used.insert(t.begin(), t.end());
    // Each triangle's own normal agrees with the polygon's orientation (+z here).
    const Vec3 n = glm::cross(quad[t[1]] - quad[t[0]], quad[t[2]] - quad[t[0]]);
    EXPECT_GT(n.z, 0.0f);
  }
  EXPECT_EQ(used.size(), 4u);
}

TEST(PolygonTriangulate, SelfIntersectingPolygonIsNotSimple) {
  EXPECT_FALSE(isSimplePolygon(xy({{0, 0}, {2, 2}, {2, 0}, {0, 1}})));  // edges 0-1 and 2-3 cross at (2/3, 2/3)
  EXPECT_TRUE(isSimplePolygon(xy({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})));
}

TEST(PolygonTriangulate, CrossingEdgesNamesTheEdgesThatCross) {
  EXPECT_EQ(crossingEdges(xy({{0, 0}, {2, 2}, {2, 0}, {0, 1}})), (std::array<std::size_t, 2>{0, 2}));
  EXPECT_EQ(crossingEdges(xy({{0, 0}, {1, 0}, {2, 2}, {1, 2}, {2, 1}})), (std::array<std::size_t, 2>{1, 3}));
  EXPECT_FALSE(crossingEdges(xy({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})));  // the L is simple
  EXPECT_FALSE(crossingEdges(xy({{0, 0}, {1, 0}, {1, 1}})));                          // a triangle cannot cross
}

TEST(PolygonTriangulate, SymmetricBowTieIsFoundAlthoughItsNetAreaIsZero) {
  // The halves wind opposite ways and cancel: Newell's normal is exactly 0,
  // so the crossing must be seen along another normal of the plane.
  const std::vector<Vec3> bowTie = xy({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
  EXPECT_EQ(glm::length(newellNormal(bowTie)), 0.0);
  EXPECT_TRUE(isDegeneratePolygon(bowTie));
  EXPECT_FALSE(isCollinearPolygon(bowTie));
  EXPECT_EQ(crossingEdges(bowTie), (std::array<std::size_t, 2>{0, 2}));
  EXPECT_FALSE(isSimplePolygon(bowTie));
  // The same in a tilted plane (z = x), and started at another vertex.
  const std::vector<Vec3> tilted = {{1, 1, 1}, {1, 0, 1}, {0, 1, 0}, {0, 0, 0}};
  EXPECT_LT(glm::length(newellNormal(tilted)), 1e-6);
  EXPECT_EQ(crossingEdges(tilted), (std::array<std::size_t, 2>{1, 3}));
}

TEST(PolygonTriangulate, CollinearVerticesAreNotABowTie) {
  const std::vector<Vec3> line = xy({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  EXPECT_TRUE(isCollinearPolygon(line));
  EXPECT_FALSE(crossingEdges(line));
  EXPECT_TRUE(isCollinearPolygon(xy({{1, 1}, {1, 1}, {1, 1}, {1, 1}})));
  EXPECT_EQ(glm::length(spanningNormal(line)), 0.0);
  // Many nearly straight corners still span a plane: a fine circle is wide, not collinear.
  std::vector<Vec3> circle;
  for (int i = 0; i < 2000; ++i) {
    const double a = 2.0 * 3.141592653589793 * i / 2000.0;
    circle.emplace_back(float(std::cos(a)), float(std::sin(a)), 0.0f);
  }
  EXPECT_FALSE(isCollinearPolygon(circle));
  EXPECT_FALSE(crossingEdges(circle));
  EXPECT_NEAR(std::fabs(glm::normalize(spanningNormal(circle)).z), 1.0, 1e-9);
}

TEST(PolygonTriangulate, ConvexCornerStartFixesAReflexSecondVertex) {
  // The L of above started so that v1 = (1, 1) is the reflex corner: then
  // (v1 - v0) x (v2 - v0) would point to -z, against the polygon's front.
  std::vector<Vec3> l = xy({{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}});
  EXPECT_LT(glm::cross(l[1] - l[0], l[2] - l[0]).z, 0.0f);
  const std::size_t start = convexCornerStart(l);
  EXPECT_NE(start, 0u);
  std::rotate(l.begin(), l.begin() + std::ptrdiff_t(start), l.end());
  EXPECT_GT(glm::cross(l[1] - l[0], l[2] - l[0]).z, 0.0f);
  EXPECT_EQ(convexCornerStart(xy({{0, 0}, {1, 0}, {1, 1}, {0, 1}})), 0u);  // a good order is kept
}

TEST(PolygonTriangulate, DegenerateTriangles) {
  EXPECT_TRUE(isDegenerateTriangle({0, 0, 0}, {1, 0, 0}, {2, 0, 0}));
  EXPECT_TRUE(isDegenerateTriangle({1, 1, 1}, {1, 1, 1}, {1, 1, 1}));
  EXPECT_FALSE(isDegenerateTriangle({0, 0, 0}, {1, 0, 0}, {0, 1e-3f, 0}));
}

}  // namespace
}  // namespace penumbra
