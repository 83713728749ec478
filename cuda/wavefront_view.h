#pragma once
// The scene as the wavefront renderer's stages read it: flat arrays behind
// raw pointers (host or device memory alike) and the per-ray queries on them
// (closest hit, any hit, shading record, area-light and filter sampling),
// all PN_HOST_DEVICE so that the kernels and the host backend run the same
// code. Built by cuda/wavefront_scene.cpp.
//
// What these functions reproduce from raytrace/ (which the GPU can not call:
// its classes are host-only and some hide their data):
//   surfaceAt        EmbreeScene::meshSurface / polygonSurface / shapeSurface
//                    (triangles in world space here, see below)
//   sampleAreaLight  AreaLights::sample
//   WfFilter         Filter::sample1D / evaluate1D (the table is built the same way)
//   cameraSampleWf   cameraSample in raytrace/camera_sample.h
// Pure math is shared, not copied: engine/shape_intersect.h, engine/sampling.h,
// engine/camera.h, engine/rng.h, raytrace/dielectric.h, raytrace/phong.h,
// raytrace/media_stack.h and raytrace/float_error.h are header-only and
// PN_HOST_DEVICE, and are included as they are (no link dependency on raytrace).
#include <cstdint>

#include "cuda/bvh_traverse.h"
#include "engine/camera.h"
#include "engine/light.h"
#include "engine/material.h"
#include "engine/rng.h"
#include "engine/sampling.h"
#include "engine/settings.h"
#include "engine/shape_intersect.h"
#include "engine/transform.h"
#include "raytrace/dielectric.h"
#include "raytrace/float_error.h"

namespace penumbra::cuda {

inline constexpr std::uint32_t kNoIndex = 0xFFFFFFFFu;
/// Set in WfHit::primitive for analytic shapes; the rest is the shape's index.
inline constexpr std::uint32_t kShapeBit = 0x80000000u;

/// One triangle for shading, by build-order id (TriangleSoup numbering).
/// Vertices are in world space: mesh instances are flattened, so the hit
/// point is interpolated from world vertices where Embree interpolates in
/// object space and transforms; the two differ by rounding only.
struct WfTriangle {
  Vec3 p0, p1, p2;
  Vec3 ng;                 // unit front normal; zero for a sliver (then the side facing the ray is used, as on the CPU)
  std::uint32_t material;
  std::int32_t normals;    // index of its first of three world-space vertex normals, -1 when flat-shaded
};

struct WfShape {
  Shape shape;  // object space
  Transform worldFromObject;
  Transform objectFromWorld;
  std::uint32_t material;
  std::uint32_t identity;  // 1 when worldFromObject is the identity
};

/// AreaLights' emitter: a triangle or an analytic shape (index into shapes).
struct WfEmitter {
  Rgb radiance;
  Vec3 p0, e1, e2, n;
  float area;
  std::uint32_t shape;     // kNoIndex for a triangle
};

enum class WfIntegrator : std::uint32_t { Raycast, Whitted };

/// raytrace/filter.cpp's importance-sampled filter: box and tent in closed
/// form, gaussian and mitchell from the same 256-bin table.
struct WfFilter {
  static constexpr int kBins = 256;
  FilterKind kind = FilterKind::Box;
  float radius = 0.5f;
  const float* binValues = nullptr;  // kBins
  const float* cdf = nullptr;        // kBins + 1
  float binWeightScale = 1.0f;

  PN_HOST_DEVICE static float mitchell1D(float x) {
    constexpr float b = 1.0f / 3.0f, c = 1.0f / 3.0f;
    x = std::fabs(x);
    if (x <= 1.0f)
      return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) * (1.0f / 6.0f);
    if (x <= 2.0f)
      return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) *
             (1.0f / 6.0f);
    return 0.0f;
  }

  PN_HOST_DEVICE float evaluate1D(float x) const {
    if (!(std::fabs(x) <= radius)) return 0.0f;
    switch (kind) {
      case FilterKind::Box: return 1.0f;
      case FilterKind::Tent: return radius - std::fabs(x);
      case FilterKind::Gaussian: {
        const float sigma = radius / 3.0f;
        const float inv = 1.0f / (2.0f * sigma * sigma);
        return glm::max(0.0f, std::exp(-x * x * inv) - std::exp(-radius * radius * inv));
      }
      case FilterKind::Mitchell: return mitchell1D(2.0f * x / radius);
    }
    return 0.0f;
  }

  PN_HOST_DEVICE float sample1D(float u, float& weight) const {
    switch (kind) {
      case FilterKind::Box:
        weight = 1.0f;
        return glm::clamp((2.0f * u - 1.0f) * radius, -radius, radius);
      case FilterKind::Tent:
        weight = 1.0f;
        return u < 0.5f ? -radius + radius * std::sqrt(2.0f * u) : radius - radius * std::sqrt(2.0f - 2.0f * u);
      case FilterKind::Gaussian:
      case FilterKind::Mitchell: {
        const Distribution1DView d{cdf, kBins, 1.0f};
        float mass;
        const int bin = d.sample(u, mass);
        const float within = mass > 0.0f ? glm::clamp((u - cdf[bin]) / mass, 0.0f, 1.0f) : 0.5f;
        const float h = 2.0f * radius / float(kBins);
        const float x = glm::clamp(-radius + (float(bin) + within) * h, -radius, radius);
        weight = evaluate1D(x) / binValues[bin] * binWeightScale;
        return x;
      }
    }
    weight = 0.0f;
    return 0.0f;
  }
};

/// Everything the stages read about the scene and the settings; passed to
/// every kernel by value (a few hundred bytes).
struct SceneView {
  const GpuBvhNode* bvhNodes = nullptr;
  const GpuTriangle* bvhTriangles = nullptr;
  const WfTriangle* triangles = nullptr;
  const Vec3* vertexNormals = nullptr;
  const WfShape* shapes = nullptr;
  std::uint32_t shapeCount = 0;
  const Material* materials = nullptr;
  const PointLight* points = nullptr;
  const SpotLight* spots = nullptr;
  const DirectionalLight* directionals = nullptr;
  std::uint32_t pointCount = 0, spotCount = 0, directionalCount = 0;
  const WfEmitter* emitters = nullptr;
  const float* emitterCdf = nullptr;  // emitterCount + 1
  std::uint32_t emitterCount = 0;
  float emitterTotal = 0.0f;
  WfFilter filter;
  CameraFrame camera{Camera{}};
  std::uint64_t seed = 1;
  std::uint32_t width = 1, height = 1;
  std::uint32_t samplesPerPixel = 1;  // the stratification count (spp rounded up to a square)
  WfIntegrator integrator = WfIntegrator::Raycast;
  int maxDepth = 0;                   // whitted: already clamped to the CPU's kMaxTreeDepth
  float minWeight = 0.0f;
  int lightSamples = 0;
  float ambient = 0.0f;
  FresnelMode fresnel = FresnelMode::Exact;
  std::uint32_t anyTransmissive = 0;

  /// Shadow-ray slots of one shaded point: one per delta light, one per area-light sample.
  PN_HOST_DEVICE std::uint32_t shadowSlots() const {
    return pointCount + spotCount + directionalCount + areaSamples();
  }
  PN_HOST_DEVICE std::uint32_t areaSamples() const {
    return emitterCount > 0 && lightSamples > 0 ? std::uint32_t(lightSamples) : 0u;
  }
  /// Random numbers one shaded point draws: three per area-light sample.
  PN_HOST_DEVICE std::uint32_t drawsPerShadedPoint() const { return 3u * areaSamples(); }
};

/// A closest hit: a triangle (build-order id), a shape (kShapeBit | index) or
/// nothing (kNoIndex). ng is the shape's world normal as Embree's callback
/// reports it; triangles leave it zero.
struct WfHit {
  float t;
  std::uint32_t primitive;
  float u, v;
  Vec3 ng;
  PN_HOST_DEVICE bool hit() const { return primitive != kNoIndex; }
};

/// EmbreeScene's SurfaceHit, the fields the integrators read.
struct WfSurface {
  Vec3 p, pError;
  Vec3 ng;  // unit front normal
  Vec3 ns;  // unit shading normal, in ng's hemisphere
  float t;
  std::uint32_t material;
  bool frontFace;
};

/// Triangles are traced with traverseBvh's RejectNearOrigin on: a ray
/// leaving an axis-aligned wall starts exactly on its plane (its error bound
/// is zero), and without pbrt's bound on t the watertight test's rounding
/// makes the wall shadow itself, where Embree's test finds t = 0 exactly and
/// misses (about 3% of the Cornell box's pixels differed before).
///
/// The shapes are few in the shipped scenes (a handful of spheres and
/// planes), so they are tested one by one after the triangle BVH rather than
/// given a BVH of their own.
PN_HOST_DEVICE inline WfHit sceneClosestHit(const SceneView& s, const Ray& ray) {
  GpuHit h;
  traverseBvh<false, true>(s.bvhNodes, s.bvhTriangles, ray, h);
  WfHit out{h.t, h.triangle, h.u, h.v, Vec3(0.0f)};
  float tFar = h.triangle != GpuHit::kNoHit ? h.t : ray.tMax;
  for (std::uint32_t i = 0; i < s.shapeCount; ++i) {
    const WfShape& shape = s.shapes[i];
    const Ray world{ray.origin, ray.tMin, ray.direction, tFar};
    const Ray object = shape.identity ? world : shape.objectFromWorld.ray(world);
    SpanPoint crossing;
    if (!closestHit(shape.shape, object, crossing)) continue;
    if (!(crossing.t > world.tMin && crossing.t < world.tMax)) continue;
    tFar = crossing.t;
    out = {crossing.t, kShapeBit | i, 0.0f, 0.0f,
           shape.identity ? crossing.normal : shape.worldFromObject.normal(crossing.normal)};
  }
  return out;
}

PN_HOST_DEVICE inline bool sceneAnyHit(const SceneView& s, const Ray& ray) {
  GpuHit h;
  if (traverseBvh<true, true>(s.bvhNodes, s.bvhTriangles, ray, h)) return true;
  for (std::uint32_t i = 0; i < s.shapeCount; ++i) {
    const WfShape& shape = s.shapes[i];
    const Ray object = shape.identity ? ray : shape.objectFromWorld.ray(ray);
    SpanPoint crossing;
    if (closestHit(shape.shape, object, crossing) && crossing.t > ray.tMin && crossing.t < ray.tMax) return true;
  }
  return false;
}

PN_HOST_DEVICE inline WfSurface surfaceAt(const SceneView& s, const Ray& ray, const WfHit& hit) {
  WfSurface out;
  out.t = hit.t;
  if (hit.primitive & kShapeBit) {
    // EmbreeScene::shapeSurface, step by step.
    const WfShape& shape = s.shapes[hit.primitive & ~kShapeBit];
    const Ray object = shape.identity ? ray : shape.objectFromWorld.ray(ray);
    const Vec3 objectNormal = shape.identity ? hit.ng : glm::transpose(Mat3(shape.worldFromObject.m)) * hit.ng;
    const SurfacePoint sp = surfacePoint(shape.shape, object, SpanPoint{hit.t, glm::normalize(objectNormal)});
    if (shape.identity) {
      out.p = sp.p;
      out.pError = sp.pError;
      out.ng = glm::normalize(sp.normal);
    } else {
      out.p = transformPointWithError(shape.worldFromObject, sp.p, sp.pError, out.pError);
      out.ng = glm::normalize(shape.worldFromObject.normal(sp.normal));
    }
    out.ns = out.ng;
    out.material = shape.material;
  } else {
    const WfTriangle& tri = s.triangles[hit.primitive];
    const float b1 = hit.u, b2 = hit.v, b0 = glm::max(0.0f, 1.0f - b1 - b2);
    out.pError = gammaBound(7) * (glm::abs(b0 * tri.p0) + glm::abs(b1 * tri.p1) + glm::abs(b2 * tri.p2));
    out.p = b0 * tri.p0 + b1 * tri.p1 + b2 * tri.p2;
    out.ng = tri.ng != Vec3(0.0f) ? tri.ng : -glm::normalize(ray.direction);
    out.ns = out.ng;
    if (tri.normals >= 0) {
      const Vec3* n = s.vertexNormals + tri.normals;
      const Vec3 world = b0 * n[0] + b1 * n[1] + b2 * n[2];
      const float len = glm::length(world);
      if (len > 0.0f && std::isfinite(len)) {
        out.ns = world / len;
        if (glm::dot(out.ns, out.ng) < 0.0f) out.ns = -out.ns;
      }
    }
    out.material = tri.material;
  }
  out.frontFace = glm::dot(ray.direction, out.ng) < 0.0f;
  return out;
}

struct WfLightSample {
  Vec3 p;
  Rgb radiance;
  float pdf;  // per solid angle at the lit point
};

/// AreaLights::sample over the flattened emitters.
PN_HOST_DEVICE inline bool sampleAreaLight(const SceneView& s, const Vec3& ref, float uSelect, Vec2 uPoint,
                                           WfLightSample& out) {
  if (s.emitterCount == 0) return false;
  const Distribution1DView choice{s.emitterCdf, int(s.emitterCount), s.emitterTotal};
  float selectPdf;
  const int index = choice.sample(uSelect, selectPdf);
  const WfEmitter& e = s.emitters[index];
  float pdfArea;
  Vec3 n;
  if (e.shape == kNoIndex) {
    const Vec3 b = sampleUniformTriangle(uPoint);
    out.p = e.p0 + b.y * e.e1 + b.z * e.e2;
    n = e.n;
    pdfArea = 1.0f / e.area;
  } else {
    const WfShape& shape = s.shapes[e.shape];
    const AreaSample a = sampleShapeArea(shape.shape, uPoint);
    const Vec3 objectNormal = glm::normalize(a.normal);
    if (shape.identity) {
      out.p = a.p;
      n = objectNormal;
      pdfArea = a.pdfArea;
    } else {
      out.p = shape.worldFromObject.point(a.p);
      n = glm::normalize(shape.worldFromObject.normal(objectNormal));
      pdfArea = a.pdfArea / shape.worldFromObject.areaScale(objectNormal);
    }
  }
  const Vec3 toRef = ref - out.p;
  const float distanceSquared = glm::dot(toRef, toRef);
  const float cosLight = glm::dot(n, toRef) / std::sqrt(distanceSquared);
  if (!(cosLight > 0.0f) || !(pdfArea > 0.0f)) return false;
  out.radiance = e.radiance;
  out.pdf = selectPdf * pdfArea * distanceSquared / cosLight;
  return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

/// raytrace/camera_sample.h's cameraSample: four draws, jitter then lens.
PN_HOST_DEVICE inline Ray cameraSampleWf(const SceneView& s, std::uint32_t x, std::uint32_t y, std::uint32_t index,
                                         Pcg32& rng, float& filterWeight) {
  const float jx = rng.nextFloat();
  const float jy = rng.nextFloat();
  const Vec2 u = stratifiedSample2D(index, s.samplesPerPixel, Vec2(jx, jy));
  float wx, wy;
  const float ox = s.filter.sample1D(u.x, wx);
  const float oy = s.filter.sample1D(u.y, wy);
  filterWeight = wx * wy;
  const float lx = rng.nextFloat();
  const float ly = rng.nextFloat();
  return s.camera.generate(float(x) + 0.5f + ox, float(y) + 0.5f + oy, Vec2(lx, ly));
}

}  // namespace penumbra::cuda
