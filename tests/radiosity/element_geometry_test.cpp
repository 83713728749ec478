#include <gtest/gtest.h>

#include <cmath>

#include "radiosity/element_geometry.h"
#include "view_factors.h"

namespace penumbra {
namespace {

TEST(ElementGeometry, PointToRectangleAtCorner) {
  // Howell B-3: the point's normal passes through a corner of the rectangle.
  for (double c : {0.1, 1.0, 10.0}) {
    const std::vector<DVec3> rect{{0, 0, c}, {0, 2, c}, {1, 2, c}, {1, 0, c}};  // facing -z
    EXPECT_NEAR(pointToPolygonFormFactor(DVec3(0), DVec3(0, 0, 1), rect, DVec3(0, 0, -1)),
                test::pointToCornerRectangle(1, 2, c), 1e-12);
  }
}

TEST(ElementGeometry, PointBehindPolygonSeesNothing) {
  const std::vector<DVec3> rect{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};  // facing +z, away from the origin
  EXPECT_EQ(pointToPolygonFormFactor(DVec3(0), DVec3(0, 0, 1), rect, DVec3(0, 0, 1)), 0.0);
}

TEST(ElementGeometry, PolygonStraddlingTheHorizonIsClipped) {
  // A wall through the point's tangent plane: only the half above counts, and
  // that half is Howell's perpendicular point-to-rectangle case, computed here
  // as the whole tall wall minus nothing below. Halving the wall below the
  // horizon must leave F unchanged.
  const DVec3 n(0, 0, 1);
  const std::vector<DVec3> above{{-1, 1, 0}, {1, 1, 0}, {1, 1, 1}, {-1, 1, 1}};   // facing -y
  const std::vector<DVec3> through{{-1, 1, -5}, {1, 1, -5}, {1, 1, 1}, {-1, 1, 1}};
  const double fa = pointToPolygonFormFactor(DVec3(0), n, above, DVec3(0, -1, 0));
  EXPECT_GT(fa, 0.0);
  EXPECT_NEAR(pointToPolygonFormFactor(DVec3(0), n, through, DVec3(0, -1, 0)), fa, 1e-12);
}

TEST(ElementGeometry, GaussLegendreIsExactForPolynomials) {
  std::vector<double> x, w;
  gaussLegendre01(4, x, w);
  double sum = 0, moment = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sum += w[i];
    moment += w[i] * std::pow(x[i], 7);  // degree 2n - 1 = 7: integral 1/8
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_NEAR(moment, 0.125, 1e-14);
}

TEST(ElementGeometry, QuadratureAveragesOverTriangles) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}, 0, 0, {});
  const std::vector<QuadraturePoint> q = elementQuadrature(mesh, 0, 3);
  DVec3 mean(0.0);
  double sum = 0.0;
  for (const QuadraturePoint& p : q) {
    mean += p.weight * p.p;
    sum += p.weight;
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_NEAR(mean.x, 2.0 / 3.0, 1e-12);  // the centroid
  EXPECT_NEAR(mean.y, 1.0 / 3.0, 1e-12);
}

TEST(ElementGeometry, UniformSamplesStayInsideAndAverageToCentroid) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, {{0, 0, 0}, {3, 0, 0}, {2, 1, 0}, {1, 1, 0}}, 0, 0, {});
  DVec3 mean(0.0);
  const int n = 200;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const DVec3 p = sampleElement(mesh, 0, (a + 0.5) / n, (b + 0.5) / n);
      EXPECT_GE(p.y, 0.0);
      EXPECT_LE(p.y, 1.0);
      EXPECT_GE(p.x, p.y - 1e-12);
      EXPECT_LE(p.x, 3.0 - p.y + 1e-12);
      mean += p / double(n * n);
    }
  // Trapezoid centroid: y = (1/3)(b1 + 2 b2)/(b1 + b2) with b1 = 3 (bottom), b2 = 1 (top).
  EXPECT_NEAR(mean.y, (3.0 + 2.0) / (3.0 * 4.0), 1e-3);
  EXPECT_NEAR(mean.x, 1.5, 1e-3);
}

}  // namespace
}  // namespace penumbra
