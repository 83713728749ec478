#include "csg/tessellate.h"

#include <algorithm>
#include <cmath>

namespace penumbra {

namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPiD;

void addPolygon(std::vector<BspPolygon>& out, std::vector<DVec3> vertices, MaterialId material) {
  // Poles and apexes repeat a vertex; a face of fewer than three corners is none.
  std::vector<DVec3> distinct;
  for (const DVec3& v : vertices)
    if (distinct.empty() || v != distinct.back()) distinct.push_back(v);
  while (distinct.size() > 1 && distinct.front() == distinct.back()) distinct.pop_back();
  if (distinct.size() < 3) return;
  BspPolygon p{std::move(distinct), DVec3(0.0), 0.0, material};
  if (setPlaneFromVertices(p)) out.push_back(std::move(p));
}

std::vector<BspPolygon> box(const Box& b, MaterialId material) {
  const DVec3 l(b.lower), u(b.upper);
  std::vector<BspPolygon> out;
  addPolygon(out, {{l.x, l.y, l.z}, {l.x, l.y, u.z}, {l.x, u.y, u.z}, {l.x, u.y, l.z}}, material);  // -x
  addPolygon(out, {{u.x, l.y, l.z}, {u.x, u.y, l.z}, {u.x, u.y, u.z}, {u.x, l.y, u.z}}, material);  // +x
  addPolygon(out, {{l.x, l.y, l.z}, {u.x, l.y, l.z}, {u.x, l.y, u.z}, {l.x, l.y, u.z}}, material);  // -y
  addPolygon(out, {{l.x, u.y, l.z}, {l.x, u.y, u.z}, {u.x, u.y, u.z}, {u.x, u.y, l.z}}, material);  // +y
  addPolygon(out, {{l.x, l.y, l.z}, {l.x, u.y, l.z}, {u.x, u.y, l.z}, {u.x, l.y, l.z}}, material);  // -z
  addPolygon(out, {{l.x, l.y, u.z}, {u.x, l.y, u.z}, {u.x, u.y, u.z}, {l.x, u.y, u.z}}, material);  // +z
  return out;
}

// On a grid of spherical (or toroidal) quads the facet's centre sinks
// further than its edges' chords, by about the sagitta of its diagonal; half
// the tolerance along each direction keeps the whole facet within it.
std::vector<BspPolygon> sphere(const Sphere& s, double tolerance, MaterialId material) {
  const int segments = circleSegments(s.radius, 0.5 * tolerance);
  const int rings = std::max(2, (segments + 1) / 2);
  const DVec3 c(s.center);
  const double r = s.radius;
  const auto at = [&](int ring, int segment) {
    const double theta = kPiD * ring / rings, phi = kTwoPi * (segment % segments) / segments;
    if (ring == 0) return c + DVec3(0, r, 0);
    if (ring == rings) return c - DVec3(0, r, 0);
    return c + r * DVec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
  };
  std::vector<BspPolygon> out;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) addPolygon(out, {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)}, material);
  return out;
}

/// Capped frustum from base to top; a zero radius closes that end in an apex.
std::vector<BspPolygon> frustum(const DVec3& base, const DVec3& top, double baseRadius, double topRadius,
                                double tolerance, MaterialId material) {
  const int segments = circleSegments(std::max(baseRadius, topRadius), tolerance);
  const DVec3 axis = glm::normalize(top - base);
  const DVec3 helper = std::fabs(axis.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 1, 0);
  const DVec3 u = glm::normalize(glm::cross(helper, axis));
  const DVec3 v = glm::cross(axis, u);  // (u, v, axis) right-handed
  const auto ring = [&](const DVec3& centre, double radius, int j) {
    const double phi = kTwoPi * (j % segments) / segments;
    return centre + radius * (std::cos(phi) * u + std::sin(phi) * v);
  };
  std::vector<BspPolygon> out;
  std::vector<DVec3> bottomCap, topCap;
  for (int j = 0; j < segments; ++j) {
    addPolygon(out, {ring(base, baseRadius, j), ring(base, baseRadius, j + 1), ring(top, topRadius, j + 1),
                     ring(top, topRadius, j)},
               material);
    bottomCap.push_back(ring(base, baseRadius, segments - j));
    topCap.push_back(ring(top, topRadius, j));
  }
  if (baseRadius > 0.0) addPolygon(out, bottomCap, material);
  if (topRadius > 0.0) addPolygon(out, topCap, material);
  return out;
}

std::vector<BspPolygon> halfSpace(const Plane& plane, MaterialId material, const Bounds3& extent) {
  const DVec3 n(plane.normal);
  const DVec3 centre = extent.empty() ? DVec3(0.0) : DVec3(extent.center());
  const double size = extent.empty() ? 1.0 : 2.0 * glm::length(DVec3(extent.diagonal())) + 1.0;
  const DVec3 onPlane = centre - (glm::dot(n, centre) - double(plane.offset)) * n;
  const DVec3 helper = std::fabs(n.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 1, 0);
  const DVec3 u = glm::normalize(glm::cross(helper, n)), v = glm::cross(n, u);
  std::vector<BspPolygon> out;
  addPolygon(out, {onPlane + size * (-u - v), onPlane + size * (u - v), onPlane + size * (u + v), onPlane + size * (v - u)},
             material);
  return out;
}

}  // namespace

int circleSegments(double radius, double tolerance) {
  if (!(tolerance > 0.0) || tolerance >= radius) return 3;
  // A chord subtending angle a leaves a sagitta of r (1 - cos(a / 2)).
  const double step = 2.0 * std::acos(1.0 - tolerance / radius);
  return std::max(3, int(std::ceil(kTwoPi / step)));
}

std::vector<BspPolygon> tessellate(const Shape& shape, double tolerance, MaterialId material, const Bounds3& extent) {
  switch (shape.kind) {
    case ShapeKind::Sphere: return sphere(shape.sphere, tolerance, material);
    case ShapeKind::Box: return box(shape.box, material);
    case ShapeKind::Cylinder:
      return frustum(DVec3(shape.cylinder.base), DVec3(shape.cylinder.top), shape.cylinder.radius,
                     shape.cylinder.radius, tolerance, material);
    case ShapeKind::Cone:
      return frustum(DVec3(shape.cone.base), DVec3(shape.cone.top), shape.cone.baseRadius, shape.cone.topRadius,
                     tolerance, material);
    case ShapeKind::Plane: return halfSpace(shape.plane, material, extent);
  }
  return {};
}

std::vector<BspPolygon> tessellate(const Torus& torus, double tolerance, MaterialId material) {
  const double bigR = torus.majorRadius, r = torus.minorRadius;
  const int around = circleSegments(bigR + r, 0.5 * tolerance), tube = circleSegments(r, 0.5 * tolerance);
  const auto at = [&](int i, int j) {
    const double phi = kTwoPi * (i % around) / around, psi = kTwoPi * (j % tube) / tube;
    const double rho = bigR + r * std::cos(psi);
    return DVec3(rho * std::cos(phi), r * std::sin(psi), rho * std::sin(phi));
  };
  std::vector<BspPolygon> out;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) addPolygon(out, {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)}, material);
  return out;
}

std::vector<BspPolygon> tessellate(const TriangleMesh& mesh, MaterialId material) {
  std::vector<BspPolygon> out;
  out.reserve(mesh.triangleCount());
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
    addPolygon(out,
               {DVec3(mesh.positions[mesh.indices[3 * t]]), DVec3(mesh.positions[mesh.indices[3 * t + 1]]),
                DVec3(mesh.positions[mesh.indices[3 * t + 2]])},
               material);
  return out;
}

void transformPolygons(std::vector<BspPolygon>& polygons, const Transform& worldFromObject) {
  const glm::dmat4 m(worldFromObject.m);
  const bool mirrors = glm::determinant(glm::dmat3(m)) < 0.0;
  for (BspPolygon& p : polygons) {
    for (DVec3& v : p.vertices) v = DVec3(m * glm::dvec4(v, 1.0));
    if (mirrors) std::reverse(p.vertices.begin(), p.vertices.end());
    setPlaneFromVertices(p);
  }
}

}  // namespace penumbra
