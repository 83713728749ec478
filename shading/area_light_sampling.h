#pragma once
// Area-light sampling, written once for raytrace/area_lights.cpp and the GPU
// wavefront renderer (cuda/wavefront_view.h): an emitter is chosen in
// proportion to its power, a point on it uniformly by area, and the density
// is turned into one per solid angle at the lit point. The emitters lie in a
// flat array behind raw pointers (host or device memory alike); an emissive
// analytic shape is looked up by index in the caller's own shape table,
// which differs between the two renderers. shading/area_light_emitters.h
// gathers the emitters from a Scene.
#include <cstdint>

#include "engine/hostdevice.h"
#include "engine/math.h"
#include "engine/sampling.h"
#include "engine/shape_intersect.h"
#include "engine/transform.h"

namespace penumbra {

/// AreaEmitter::shape of a triangle.
inline constexpr std::uint32_t kTriangleEmitter = 0xFFFFFFFFu;

/// A triangle (world space) or an analytic shape that emits.
struct AreaEmitter {
  Rgb radiance;
  // Triangles: the first vertex, the two edges from it, the unit front normal.
  Vec3 p0, e1, e2, n;
  float area;           // world area
  std::uint32_t shape;  // index into the scene's shapes, kTriangleEmitter for a triangle
};

struct AreaLightSample {
  Vec3 p;         // the point on the emitter
  Vec3 n;         // its unit normal, the emitting side
  Rgb radiance;   // L_e leaving p towards the lit point
  float pdf;      // per unit solid angle at the lit point, the emitter's selection included
  std::uint32_t emitter;
};

/// The emitters and their selection table (by power), count + 1 entries.
struct AreaEmitterView {
  const AreaEmitter* emitters = nullptr;
  const float* cdf = nullptr;
  std::uint32_t count = 0;
  float totalWeight = 0.0f;
};

/// An emissive shape as the caller keeps it.
struct EmitterShape {
  const Shape* shape;
  const Transform* worldFromObject;
  bool identity;  // worldFromObject is the identity: the point is used as sampled
};

/// Power of a one-sided Lambertian emitter, pi L_e A, per channel.
PN_HOST_DEVICE inline Rgb emittedPower(const Rgb& radiance, float area) { return kPi * area * radiance; }

/// The selection weight of an emitter: its power summed over the channels,
/// so a pure-blue lamp is chosen as often as a grey one of the same power.
PN_HOST_DEVICE inline float selectionWeight(const Rgb& power) { return power.x + power.y + power.z; }

/// A point on an emitter as seen from `ref`: uSelect picks the emitter,
/// uPoint the point on it; shapeAt(i) gives shape i as an EmitterShape.
/// False when the point faces away from ref or the density is zero; then
/// the sample contributes nothing.
template <class ShapeAt>
PN_HOST_DEVICE inline bool sampleAreaEmitters(const AreaEmitterView& lights, const ShapeAt& shapeAt, const Vec3& ref,
                                              float uSelect, Vec2 uPoint, AreaLightSample& out) {
  if (lights.count == 0) return false;
  const Distribution1DView choice{lights.cdf, int(lights.count), lights.totalWeight};
  float selectPdf;
  const int index = choice.sample(uSelect, selectPdf);
  const AreaEmitter& e = lights.emitters[index];

  float pdfArea;
  if (e.shape == kTriangleEmitter) {
    const Vec3 b = sampleUniformTriangle(uPoint);
    out.p = e.p0 + b.y * e.e1 + b.z * e.e2;
    out.n = e.n;
    pdfArea = 1.0f / e.area;
  } else {
    const EmitterShape s = shapeAt(e.shape);
    const AreaSample a = sampleShapeArea(*s.shape, uPoint);
    const Vec3 objectNormal = glm::normalize(a.normal);
    if (s.identity) {
      out.p = a.p;
      out.n = objectNormal;
      pdfArea = a.pdfArea;
    } else {
      // Uniform in object space is not uniform in world space under uneven
      // scaling: the density divides by the local area scale.
      out.p = s.worldFromObject->point(a.p);
      out.n = glm::normalize(s.worldFromObject->normal(objectNormal));
      pdfArea = a.pdfArea / s.worldFromObject->areaScale(objectNormal);
    }
  }

  const Vec3 toRef = ref - out.p;
  const float distanceSquared = glm::dot(toRef, toRef);
  const float cosLight = glm::dot(out.n, toRef) / std::sqrt(distanceSquared);
  if (!(cosLight > 0.0f) || !(pdfArea > 0.0f)) return false;  // the back, or the point itself
  out.radiance = e.radiance;
  out.pdf = selectPdf * pdfArea * distanceSquared / cosLight;
  out.emitter = std::uint32_t(index);
  return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

/// The density, per unit solid angle at ref and with the emitter's selection,
/// with which sampleAreaEmitters picks point p of emitter `index` (its
/// unit outward normal there is `normal`; triangles use their own): what
/// multiple importance sampling weighs a hit on an emitter with.
template <class ShapeAt>
PN_HOST_DEVICE inline float areaEmitterPdf(const AreaEmitterView& lights, const ShapeAt& shapeAt, std::uint32_t index,
                                           const Vec3& p, Vec3 normal, const Vec3& ref) {
  const AreaEmitter& e = lights.emitters[index];
  float pdfArea;
  if (e.shape == kTriangleEmitter) {
    normal = e.n;
    pdfArea = 1.0f / e.area;
  } else {
    // sampleShapeArea is uniform by the object's area; under a stretching
    // transform its density divides by the local area scale, as sampled.
    const EmitterShape s = shapeAt(e.shape);
    pdfArea = 1.0f / shapeArea(*s.shape);
    if (!s.identity) {
      const Vec3 objectNormal = glm::normalize(glm::transpose(Mat3(s.worldFromObject->m)) * normal);
      pdfArea /= s.worldFromObject->areaScale(objectNormal);
    }
  }
  const Vec3 toRef = ref - p;
  const float distanceSquared = glm::dot(toRef, toRef);
  const float cosLight = glm::dot(normal, toRef) / std::sqrt(distanceSquared);
  if (!(cosLight > 0.0f)) return 0.0f;
  const Distribution1DView choice{lights.cdf, int(lights.count), lights.totalWeight};
  return choice.probability(int(index)) * pdfArea * distanceSquared / cosLight;
}

}  // namespace penumbra
