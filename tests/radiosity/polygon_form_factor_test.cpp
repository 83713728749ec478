// The exact polygon-to-polygon form factor (radiosity/polygon_form_factor.h)
// against closed forms and brute-force integration written in the tests: the
// edge-pair log integrals at the singular configurations (shared edge, shared
// vertex, parallel and nearly touching edges), and whole polygon pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "brute_force_form_factor.h"
#include "radiosity/polygon_form_factor.h"
#include "view_factors.h"

namespace penumbra {
namespace {

/// The integral of ln|x - y| over two segments by nested adaptive Gauss, the
/// inner one split where the log is singular. The inner tolerance is far
/// below the outer's, or the outer would chase the inner's noise.
double bruteForceLogIntegral(const DVec3& p0, const DVec3& p1, const DVec3& q0, const DVec3& q1) {
  const double lp = glm::length(p1 - p0), lq = glm::length(q1 - q0);
  const auto inner = [&](double s) {
    const DVec3 x = p0 + s * (p1 - p0);
    // Graded towards t where y is closest to x, so the log singularity sits at a piece's end.
    const DVec3 v = q1 - q0;
    const double t = std::clamp(glm::dot(x - q0, v) / glm::dot(v, v), 0.0, 1.0);
    const auto f = [&](double tt) { return std::log(glm::length(x - q0 - tt * v)); };
    double sum = 0.0;
    if (t > 0.0) sum += test::adaptiveGauss(f, 0.0, t, 1e-12);
    if (t < 1.0) sum += test::adaptiveGauss(f, t, 1.0, 1e-12);
    return sum * lq;
  };
  return lp * (test::adaptiveGauss(inner, 0.0, 0.5, 1e-10) + test::adaptiveGauss(inner, 0.5, 1.0, 1e-10));
}

TEST(SegmentLogIntegral, EqualCollinearSegmentsHaveTheClosedForm) {
  // The integral over [0, L]^2 of ln|s - t| is L^2 (ln L - 3/2).
  for (double l : {1e-3, 1.0, 37.0}) {
    const double exact = l * l * (std::log(l) - 1.5);
    EXPECT_NEAR(segmentLogIntegral(DVec3(0), DVec3(l, 0, 0), DVec3(0), DVec3(l, 0, 0)), exact, 1e-13 * l * l * 10);
    EXPECT_NEAR(segmentLogIntegral(DVec3(0), DVec3(l, 0, 0), DVec3(l, 0, 0), DVec3(0)), exact, 1e-13 * l * l * 10);
  }
}

TEST(SegmentLogIntegral, AgreesWithBruteForceAtSingularAndNearConfigurations) {
  struct Pair {
    DVec3 p0, p1, q0, q1;
    const char* what;
  };
  const std::vector<Pair> pairs{
      {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0.3, 0.8, 0}, "shared vertex, 69 degrees"},
      {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {-1, 0.01, 0}, "shared vertex, nearly reversed"},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1.5, 0.02, 0.01}, "end to end, nearly collinear"},
      {{0, 0, 0}, {1, 0, 0}, {0.5, 0, 0}, {2, 0, 0}, "overlapping collinear"},
      {{0, 0, 0}, {1, 0, 0}, {0.2, 0.001, 0}, {0.9, 0.001, 0}, "parallel 0.001 apart"},
      {{0, 0, 0}, {1, 0, 0}, {0.5, -0.5, 0.001}, {0.5, 0.5, 0.001}, "skew, crossing 0.001 apart"},
      {{0, 0, 0}, {1, 0, 0}, {0.5, 0.0, 0.0}, {0.6, 1.0, 0.0}, "T: one end on the other edge"},
      {{0, 0, 0}, {0.01, 0, 0}, {0, 0, 0}, {0, 0, 1}, "perpendicular, shared vertex, lengths 0.01 and 1"},
      {{0, 0, 0}, {1, 0, 0}, {3, 2, 1}, {4, 5, 2}, "far apart"},
  };
  for (const Pair& p : pairs) {
    const double got = segmentLogIntegral(p.p0, p.p1, p.q0, p.q1);
    const double reference = bruteForceLogIntegral(p.p0, p.p1, p.q0, p.q1);
    const double scale = glm::length(p.p1 - p.p0) * glm::length(p.q1 - p.q0);
    std::printf("  %-50s %.12f brute force %.12f\n", p.what, got, reference);
    EXPECT_NEAR(got, reference, 1e-8 * scale) << p.what;
    // Symmetric in the two segments and in their directions.
    EXPECT_NEAR(segmentLogIntegral(p.q0, p.q1, p.p0, p.p1), got, 1e-11 * scale) << p.what;
    EXPECT_NEAR(segmentLogIntegral(p.p1, p.p0, p.q1, p.q0), got, 1e-11 * scale) << p.what;
  }
}

std::vector<DVec3> floorRect(double a, double b) { return {{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}}; }
std::vector<DVec3> ceilingRect(double a, double b, double c) { return {{0, 0, c}, {0, b, c}, {a, b, c}, {a, 0, c}}; }
/// In the plane y = 0 over x in [x0, x0 + l], z in [0, h], facing +y.
std::vector<DVec3> wall(double x0, double l, double h) {
  return {{x0, 0, 0}, {x0, 0, h}, {x0 + l, 0, h}, {x0 + l, 0, 0}};
}
/// The floor rectangle on y >= 0 with edge l along x from 0.
std::vector<DVec3> floorBeside(double l, double w) { return {{0, 0, 0}, {l, 0, 0}, {l, w, 0}, {0, w, 0}}; }

double relative(double got, double exact) { return std::abs(got - exact) / exact; }

// Up to 10 times the size apart: farther, the terms of the contour sum cancel
// to more digits than double keeps (1e-4 relative at 100 times the size, which
// the next test shows), and the analytic method takes the point average there.
TEST(PolygonFormFactor, ParallelRectanglesC11) {
  const DVec3 up(0, 0, 1), down(0, 0, -1);
  for (double b : {0.01, 0.1, 1.0, 10.0, 100.0})
    for (double size : {std::min(1.0, b), std::max(1.0, b)})
      for (double sep : {0.01, 0.1, 1.0, 10.0}) {
        const double c = sep * size;
        const double exact = test::parallelRectangles(1, b, c);
        const double got = polygonFormFactorArea(floorRect(1, b), up, ceilingRect(1, b, c), down) / b;
        EXPECT_LT(relative(got, exact), 1e-6) << "1 x " << b << " at " << c << ": " << got << " vs " << exact;
      }
}

TEST(PolygonFormFactor, CancellationFarApart) {
  // Why far pairs take another route: at 100 times the size the result is
  // what is left of terms 1e4 times larger, and 1e-6 is out of reach.
  const double exact = test::parallelRectangles(1, 0.01, 100);
  const double got = polygonFormFactorArea(floorRect(1, 0.01), DVec3(0, 0, 1), ceilingRect(1, 0.01, 100), DVec3(0, 0, -1)) / 0.01;
  std::printf("  1 x 0.01 at 100: relative error %.1e\n", relative(got, exact));
  EXPECT_LT(relative(got, exact), 1e-3);
}

TEST(PolygonFormFactor, PerpendicularRectanglesWithACommonEdgeC14) {
  const DVec3 up(0, 0, 1), side(0, 1, 0);
  for (double w : {0.01, 0.1, 1.0, 10.0, 100.0})
    for (double h : {0.01, 0.1, 1.0, 10.0, 100.0}) {
      const double exact = test::perpendicularRectangles(1, w, h);
      const double got = polygonFormFactorArea(floorBeside(1, w), up, wall(0, 1, h), side) / w;
      EXPECT_LT(relative(got, exact), 1e-6) << "w " << w << " h " << h << ": " << got << " vs " << exact;
    }
  // The case: a common edge 0.01 long between two 0.01 x 1 strips.
  const double exact = test::perpendicularRectangles(0.01, 1, 1);
  EXPECT_LT(relative(polygonFormFactorArea(floorBeside(0.01, 1), up, wall(0, 0.01, 1), side) / 0.01, exact), 1e-6);
}

TEST(PolygonFormFactor, PerpendicularRectanglesTouchingAtACorner) {
  const DVec3 up(0, 0, 1), side(0, 1, 0);
  for (double w : {0.01, 1.0, 100.0})
    for (double h : {0.01, 1.0, 100.0}) {
      const double exact = test::perpendicularRectanglesAtCorner(1, w, h);
      const double got = polygonFormFactorArea(floorBeside(1, w), up, wall(-1, 1, h), side) / w;
      EXPECT_LT(relative(got, exact), 1e-6) << "w " << w << " h " << h << ": " << got << " vs " << exact;
    }
}

TEST(PolygonFormFactor, SymmetricOrientationFreeAndScaleInvariant) {
  const std::vector<DVec3> a = floorBeside(1, 0.3);
  const std::vector<DVec3> b = wall(0.2, 0.5, 0.7);
  const DVec3 up(0, 0, 1), side(0, 1, 0);
  const double f = polygonFormFactorArea(a, up, b, side);
  EXPECT_NEAR(polygonFormFactorArea(b, side, a, up), f, 1e-14);
  const std::vector<DVec3> reversed(b.rbegin(), b.rend());
  EXPECT_NEAR(polygonFormFactorArea(a, up, reversed, side), f, 1e-14);
  std::vector<DVec3> as = a, bs = b;
  for (DVec3& v : as) v = 1e3 * v + DVec3(5e3, -2e3, 7e3);
  for (DVec3& v : bs) v = 1e3 * v + DVec3(5e3, -2e3, 7e3);
  EXPECT_NEAR(polygonFormFactorArea(as, up, bs, side) / 1e6, f, 1e-12);
}

TEST(PolygonFormFactor, PartsBehindTheOtherPlaneAreClippedOff) {
  // A wall reaching below the floor sees the floor only with its upper part,
  // and the floor's F to it is that of the upper part alone.
  const DVec3 up(0, 0, 1), side(0, 1, 0);
  const std::vector<DVec3> through{{0, 0, -3}, {0, 0, 1}, {1, 0, 1}, {1, 0, -3}};
  EXPECT_NEAR(polygonFormFactorArea(floorBeside(1, 1), up, through, side),
              polygonFormFactorArea(floorBeside(1, 1), up, wall(0, 1, 1), side), 1e-13);
}

TEST(PolygonFormFactor, TiltedTriangleAgainstBruteForce) {
  const std::vector<DVec3> tri{{0.1, 0.2, 0.05}, {0.9, 0.1, 0.3}, {0.4, 0.8, 0.6}};
  const DVec3 n = glm::normalize(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
  const std::vector<DVec3> quad{{-0.5, -0.5, 1.5}, {-0.5, 1.5, 1.3}, {1.5, 1.5, 1.7}, {1.5, -0.5, 1.9}};
  const DVec3 m = -glm::normalize(glm::cross(quad[1] - quad[0], quad[2] - quad[0]));
  const DVec3 mq = glm::dot(m, tri[0] - quad[0]) > 0 ? m : -m;
  const DVec3 nt = glm::dot(n, quad[0] - tri[0]) > 0 ? n : -n;
  // Brute force assumes each wholly in front of the other.
  for (const DVec3& v : quad) ASSERT_GT(glm::dot(nt, v - tri[0]), 0.0);
  for (const DVec3& v : tri) ASSERT_GT(glm::dot(mq, v - quad[0]), 0.0);
  const double area = 0.5 * glm::length(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
  const double reference = test::bruteForceFormFactor(tri, nt, quad, 1e-9);
  EXPECT_LT(relative(polygonFormFactorArea(tri, nt, quad, mq) / area, reference), 1e-7);
}

}  // namespace
}  // namespace penumbra
