#include "validation/ray_sets.h"

#include <algorithm>
#include <cmath>

#include "engine/rng.h"

namespace penumbra::cuda {

namespace {

constexpr float kPi = 3.14159265358979f;

Vec3 vertexOf(const TriangleSoup& soup, std::uint32_t triangle, int k) {
  return soup.vertices[3 * std::size_t(triangle) + std::size_t(k)];
}

Vec3 geometricNormal(const TriangleSoup& soup, std::uint32_t triangle) {
  const Vec3 a = vertexOf(soup, triangle, 0), b = vertexOf(soup, triangle, 1), c = vertexOf(soup, triangle, 2);
  const Vec3 n = glm::cross(b - a, c - a);
  const float length = glm::length(n);
  return length > 0.0f ? n / length : Vec3(0.0f, 0.0f, 1.0f);
}

/// A direction about unit n with density cos(theta) / pi.
Vec3 cosineDirection(const Vec3& n, Pcg32& rng) {
  const float r = std::sqrt(rng.nextFloat()), phi = 2.0f * kPi * rng.nextFloat();
  const Vec3 helper = std::fabs(n.x) > 0.5f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
  const Vec3 s = glm::normalize(glm::cross(helper, n)), t = glm::cross(n, s);
  return r * std::cos(phi) * s + r * std::sin(phi) * t + std::sqrt(std::max(0.0f, 1.0f - r * r)) * n;
}

Vec3 uniformSphere(Pcg32& rng) {
  const float z = 1.0f - 2.0f * rng.nextFloat(), phi = 2.0f * kPi * rng.nextFloat();
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// A bound on the rounding error of a point computed as o + t d, or from barycentrics.
Vec3 pointError(const Vec3& p) { return gammaBound(7) * glm::abs(p) + Vec3(1e-7f); }

}  // namespace

Vec3 spawnOrigin(const TriangleSoup& soup, const Ray& ray, const ReferenceHit& hit, Vec3& normalTowardsRay) {
  Vec3 n = geometricNormal(soup, hit.triangle);
  if (glm::dot(n, ray.direction) > 0.0f) n = -n;
  normalTowardsRay = n;
  const Vec3 p = ray.at(hit.t);
  return offsetRayOrigin(p, pointError(p) + gammaBound(3) * glm::abs(hit.t * ray.direction), n, n);
}

std::vector<Ray> primaryRays(const Camera& camera, int width, int height) {
  Camera c = camera;
  c.width = width;
  c.height = height;
  const CameraFrame frame(c);
  std::vector<Ray> rays;
  rays.reserve(std::size_t(width) * std::size_t(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) rays.push_back(frame.generate(float(x) + 0.5f, float(y) + 0.5f));
  return rays;
}

std::vector<Ray> tiledPrimaryRays(const Camera& camera, int width, int height, int tileWidth, int tileHeight) {
  Camera c = camera;
  c.width = width;
  c.height = height;
  const CameraFrame frame(c);
  std::vector<Ray> rays;
  rays.reserve(std::size_t(std::max(0, width)) * std::size_t(std::max(0, height)));
  tileWidth = std::max(1, tileWidth);
  tileHeight = std::max(1, tileHeight);
  for (int ty = 0; ty < height; ty += tileHeight)
    for (int tx = 0; tx < width; tx += tileWidth)
      for (int y = ty; y < std::min(height, ty + tileHeight); ++y)
        for (int x = tx; x < std::min(width, tx + tileWidth); ++x)
          rays.push_back(frame.generate(float(x) + 0.5f, float(y) + 0.5f));
  return rays;
}

namespace {

/// One ray from each hit of `rays`, in order: next(origin, normal) leaving the surface hit.
template <class Next>
std::vector<Ray> raysFromHits(const TriangleSoup& soup, const std::vector<Ray>& rays,
                              const std::vector<ReferenceHit>& hits, const Next& next) {
  std::vector<Ray> out;
  out.reserve(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (hits[i].triangle == kNoReferenceHit) continue;
    Vec3 n;
    const Vec3 o = spawnOrigin(soup, rays[i], hits[i], n);
    out.push_back(next(o, n));
  }
  return out;
}

}  // namespace

std::vector<Ray> shadowRays(const TriangleSoup& soup, const std::vector<Ray>& rays,
                            const std::vector<ReferenceHit>& hits, const Bounds3& target, std::uint64_t seed) {
  Pcg32 rng(seed, 11);
  return raysFromHits(soup, rays, hits, [&](const Vec3& o, const Vec3&) {
    const Vec3 d = target.diagonal();
    const Vec3 to = target.lower + Vec3(rng.nextFloat() * d.x, rng.nextFloat() * d.y, rng.nextFloat() * d.z);
    return Ray{o, 0.0f, to - o, 1.0f - 1e-4f};
  });
}

std::vector<Ray> diffuseRays(const TriangleSoup& soup, const std::vector<Ray>& rays,
                             const std::vector<ReferenceHit>& hits, std::uint64_t seed) {
  Pcg32 rng(seed, 13);
  return raysFromHits(soup, rays, hits,
                      [&](const Vec3& o, const Vec3& n) { return Ray{o, 0.0f, cosineDirection(n, rng), kInfinity}; });
}

std::vector<Ray> hardRays(const TriangleSoup& soup, HardRayKind kind, std::size_t count, std::uint64_t seed) {
  Pcg32 rng(seed, 17 + 2 * std::uint64_t(kind));
  std::vector<Ray> out;
  if (soup.size() == 0) return out;
  Bounds3 bounds;
  for (const Vec3& v : soup.vertices) bounds.extend(v);
  const float scale = glm::length(bounds.diagonal());
  auto randomTriangle = [&] { return std::uint32_t(rng.nextU32() % std::uint32_t(soup.size())); };
  auto outside = [&] { return bounds.center() + 1.5f * scale * uniformSphere(rng); };

  for (std::size_t i = 0; kind == HardRayKind::StartOnSurface && i < count; ++i) {
    const std::uint32_t t = randomTriangle();
    float b1 = rng.nextFloat(), b2 = rng.nextFloat();
    if (b1 + b2 > 1.0f) { b1 = 1.0f - b1; b2 = 1.0f - b2; }
    const Vec3 a = vertexOf(soup, t, 0);
    const Vec3 p = a + b1 * (vertexOf(soup, t, 1) - a) + b2 * (vertexOf(soup, t, 2) - a);
    const Vec3 d = uniformSphere(rng);
    Vec3 n = geometricNormal(soup, t);
    if (glm::dot(n, d) < 0.0f) n = -n;
    out.push_back({offsetRayOrigin(p, pointError(p), n, d), 0.0f, d, kInfinity});
  }
  for (std::size_t i = 0; kind == HardRayKind::Grazing && i < count; ++i) {
    const std::uint32_t t = randomTriangle();
    const Vec3 a = vertexOf(soup, t, 0), b = vertexOf(soup, t, 1), c = vertexOf(soup, t, 2);
    const Vec3 centroid = (a + b + c) / 3.0f;
    const Vec3 n = geometricNormal(soup, t);
    const Vec3 inPlane = glm::normalize(b - a);
    // 0.06 to 0.6 degrees off the plane: grazing, yet the crossing point is
    // defined to about 1e-5 relative, so two float tracers can agree on it.
    const float tilt = (rng.nextFloat() < 0.5f ? -1.0f : 1.0f) * (1e-3f + 9e-3f * rng.nextFloat());
    const Vec3 d = glm::normalize(inPlane + tilt * n);
    out.push_back({centroid - glm::length(b - a) * d, 0.0f, d, kInfinity});
  }
  for (std::size_t i = 0; kind == HardRayKind::AtEdgeOrVertex && i < count; ++i) {
    const std::uint32_t t = randomTriangle();
    const int k = int(rng.nextU32() % 3u);
    const Vec3 a = vertexOf(soup, t, k), b = vertexOf(soup, t, (k + 1) % 3);
    const Vec3 target = (i % 4 == 0) ? a : a + rng.nextFloat() * (b - a);
    const Vec3 o = outside();
    out.push_back({o, 0.0f, target - o, kInfinity});
  }
  for (std::size_t i = 0; kind == HardRayKind::AlongEdge && i < count; ++i) {
    const std::uint32_t t = randomTriangle();
    const int k = int(rng.nextU32() % 3u);
    const Vec3 a = vertexOf(soup, t, k), b = vertexOf(soup, t, (k + 1) % 3);
    out.push_back({a - 0.5f * (b - a), 0.0f, b - a, kInfinity});
  }
  return out;
}

}  // namespace penumbra::cuda
