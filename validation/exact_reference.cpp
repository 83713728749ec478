#include "validation/exact_reference.h"

#include <algorithm>
#include <cmath>

namespace penumbra::cuda {
namespace {

/// Relative to the largest coordinate in play, how far a float tracer's
/// rounding reaches: the watertight test's shear is off by at most 6 ulps of
/// it, Embree's test by more; 4e-6 is about 70 ulps.
constexpr double kFloatReach = 4e-6;

struct Crossing {
  double t = 0.0;
  double insideBy = -1.0;  // smallest barycentric
  /// How far, in barycentric terms and in t, float rounding can move this
  /// crossing: answers within these of an edge or of the ray's ends may go either way.
  double edgeSlack = 0.0, tSlack = 0.0;
  bool exists = false;     // the line meets the triangle's plane at one point
};

double largestMagnitude(const DVec3& p) { return std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}); }

Crossing crossInDouble(const std::vector<Vec3>& vertices, std::size_t triangle, const Ray& ray) {
  const DVec3 o(ray.origin), d(ray.direction);
  const DVec3 p0(vertices[3 * triangle]), p1(vertices[3 * triangle + 1]), p2(vertices[3 * triangle + 2]);
  const DVec3 e1 = p1 - p0, e2 = p2 - p0;
  const DVec3 pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  Crossing c;
  // Parallel to the plane (an along-edge ray): no single distance exists.
  if (!(std::fabs(det) > 1e-30 * glm::length(d) * glm::length(e1) * glm::length(e2))) return c;
  const DVec3 tv = o - p0;
  const DVec3 q = glm::cross(tv, e1);
  const double u = glm::dot(tv, pv) / det, v = glm::dot(d, q) / det;
  c.t = glm::dot(e2, q) / det;
  c.insideBy = std::min({u, v, 1.0 - u - v});
  double scale = largestMagnitude(o);
  for (const DVec3& p : {p0, p1, p2}) scale = std::max(scale, largestMagnitude(p));
  const double longestEdge = std::max({glm::length(e1), glm::length(e2), glm::length(p2 - p1)});
  c.edgeSlack = kFloatReach * scale / std::max(longestEdge, 1e-300);
  c.tSlack = kFloatReach * scale / std::max(glm::length(d), 1e-300);
  c.exists = true;
  return c;
}

/// A hit a float tracer must report: inside the triangle and the interval by more than rounding.
bool certain(const Ray& ray, const Crossing& c) {
  return c.insideBy > c.edgeSlack && c.t > double(ray.tMin) + c.tSlack && c.t < double(ray.tMax) - c.tSlack;
}

/// A hit a float tracer may report: inside both to within rounding.
bool possible(const Ray& ray, const Crossing& c) {
  return c.insideBy >= -c.edgeSlack && c.t > double(ray.tMin) - c.tSlack && c.t < double(ray.tMax) + c.tSlack;
}

}  // namespace

ExactAnswers::ExactAnswers(const std::vector<Vec3>& vertices, const Ray& ray) : closestCertain_(kInfinity) {
  const std::size_t triangles = vertices.size() / 3;
  for (std::size_t i = 0; i < triangles; ++i) {
    const Crossing c = crossInDouble(vertices, i, ray);
    if (!c.exists) continue;
    if (possible(ray, c)) possible_.push_back(std::uint32_t(i));
    if (certain(ray, c)) {
      anyCertain_ = true;
      if (c.t < closestCertain_) closestCertain_ = c.t, closestCertainSlack_ = c.tSlack;
    }
  }
}

bool ExactAnswers::allowsClosest(std::uint32_t triangle, double t) const {
  if (triangle == kNoTriangle) return !anyCertain_;
  const bool named = std::find(possible_.begin(), possible_.end(), triangle) != possible_.end();
  return named && t <= closestCertain_ + closestCertainSlack_;
}

}  // namespace penumbra::cuda
