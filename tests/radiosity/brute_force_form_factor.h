#pragma once
// A reference area-to-area form factor that shares no code with the library:
// Lambert's point-to-polygon formula, written out again, integrated over the
// emitting polygon by nested adaptive Gauss-Legendre (a 6-point rule against
// the two 6-point rules on its halves), over the fan triangles from the
// polygon's centroid. Slow, but it converges to any tolerance for the
// configurations the tests use (every point of one polygon in front of the
// other's plane, nothing between them), so it checks the closed forms too.
#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include "engine/math.h"

namespace penumbra::test {

/// F from a differential area at x (unit normal n) to a convex polygon wholly
/// in front of it: 1/(2 pi) |sum over edges of beta (n . unit normal of the plane of x and the edge)|.
inline double lambertPointToPolygon(const DVec3& x, const DVec3& n, std::span<const DVec3> polygon) {
  double sum = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const DVec3 a = polygon[k] - x, b = polygon[(k + 1) % polygon.size()] - x;
    const DVec3 g = glm::cross(a, b);
    const double len = glm::length(g);
    if (len == 0.0) continue;
    sum += std::atan2(len, glm::dot(a, b)) * glm::dot(n, g) / len;
  }
  return std::abs(sum) / (2.0 * 3.14159265358979323846);
}

/// The integral of f over [a, b] to an absolute tolerance (depth-limited).
inline double adaptiveGauss(const std::function<double(double)>& f, double a, double b, double tolerance,
                            int depth = 0) {
  static const double x[6] = {-0.932469514203152, -0.661209386466265, -0.238619186083197,
                              0.238619186083197,  0.661209386466265,  0.932469514203152};
  static const double w[6] = {0.171324492379170, 0.360761573048139, 0.467913934572691,
                              0.467913934572691, 0.360761573048139, 0.171324492379170};
  const auto rule = [&](double lo, double hi) {
    double s = 0.0;
    for (int k = 0; k < 6; ++k) s += w[k] * f(0.5 * (lo + hi) + 0.5 * (hi - lo) * x[k]);
    return 0.5 * (hi - lo) * s;
  };
  const double m = 0.5 * (a + b);
  const double whole = rule(a, b), halves = rule(a, m) + rule(m, b);
  // Past a relative 1e-14 the difference is rounding, not truncation.
  const double difference = std::abs(whole - halves);
  if (difference <= tolerance || difference <= 1e-14 * std::abs(halves) || depth > 40) return halves;
  return adaptiveGauss(f, a, m, 0.5 * tolerance, depth + 1) + adaptiveGauss(f, m, b, 0.5 * tolerance, depth + 1);
}

/// F from polygon `from` (unit normal nFrom) to what `visible(x)` says of
/// the other polygon is seen from x (a convex polygon, maybe empty), by brute
/// force to about `tolerance` relative to the value at from's centroid.
template <class Visible>
double bruteForceVisibleFormFactor(std::span<const DVec3> from, const DVec3& nFrom, const Visible& visible,
                                   double tolerance) {
  DVec3 c(0.0);
  for (const DVec3& v : from) c += v;
  c /= double(from.size());
  double area = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k)
    area += 0.5 * glm::length(glm::cross(from[k] - c, from[(k + 1) % from.size()] - c));
  // The value at the centroid sets the absolute tolerance.
  const auto kernel = [&](const DVec3& x) {
    const std::vector<DVec3> part = visible(x);
    return part.size() < 3 ? 0.0 : lambertPointToPolygon(x, nFrom, part);
  };
  const double tol = 0.5 * tolerance * std::max(kernel(c), 1e-3) / double(from.size());
  double f = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k) {
    // The fan triangle p(u, v) = c + u (e0 + v e1), whose Jacobian is u times twice its area.
    const DVec3 e0 = from[k] - c, e1 = from[(k + 1) % from.size()] - from[k];
    const double twiceArea = glm::length(glm::cross(e0, e1));
    const auto inner = [&](double u) {
      return u * adaptiveGauss([&](double v) { return kernel(c + u * (e0 + v * e1)); }, 0.0, 1.0, tol);
    };
    f += twiceArea / area * adaptiveGauss(inner, 0.0, 1.0, tol);
  }
  return f;
}

/// F from polygon `from` to polygon `to`, nothing between them.
inline double bruteForceFormFactor(std::span<const DVec3> from, const DVec3& nFrom, std::span<const DVec3> to,
                                   double tolerance) {
  const std::vector<DVec3> all(to.begin(), to.end());
  return bruteForceVisibleFormFactor(from, nFrom, [&](const DVec3&) { return all; }, tolerance);
}

}  // namespace penumbra::test
