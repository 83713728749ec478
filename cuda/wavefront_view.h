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
//   cameraSampleWf   cameraSample in raytrace/camera_sample.h
// Pure math is shared, not copied: engine/shape_intersect.h, engine/sampling.h,
// engine/camera.h, engine/rng.h, shading/dielectric.h, shading/phong.h,
// shading/media_stack.h, engine/float_error.h, shading/filter_table.h
// (the filters: FilterView), shading/area_light_sampling.h (AreaLights::sample)
// and shading/whitted_tree.h are header-only and PN_HOST_DEVICE, and are
// included as they are (cuda/ links engine and shading, not raytrace).
#include <cstdint>

#include "cuda/bvh_traverse.h"
#include "engine/camera.h"
#include "engine/float_error.h"
#include "engine/light.h"
#include "engine/material.h"
#include "engine/rng.h"
#include "engine/sampling.h"
#include "engine/settings.h"
#include "engine/shape_intersect.h"
#include "engine/transform.h"
#include "shading/area_light_sampling.h"
#include "shading/dielectric.h"
#include "shading/filter_table.h"
#include "shading/light_sampling.h"
#include "shading/whitted_tree.h"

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

enum class WfIntegrator : std::uint32_t { Raycast, Whitted };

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
  DeltaLightView lights;
  const AreaEmitter* emitters = nullptr;
  const float* emitterCdf = nullptr;  // emitterCount + 1
  std::uint32_t emitterCount = 0;
  float emitterTotal = 0.0f;
  FilterView filter;
  CameraFrame camera{Camera{}};
  std::uint64_t seed = 1;
  std::uint32_t width = 1, height = 1;
  std::uint32_t samplesPerPixel = 1;  // the stratification count (spp rounded up to a square)
  WfIntegrator integrator = WfIntegrator::Raycast;
  int maxDepth = 0;                   // whitted: already clamped to kWhittedMaxTreeDepth
  float minWeight = 0.0f;
  int lightSamples = 0;
  float ambient = 0.0f;
  FresnelMode fresnel = FresnelMode::Exact;
  std::uint32_t anyTransmissive = 0;

  /// Shadow-ray slots of one shaded point: one per delta light, one per area-light sample.
  PN_HOST_DEVICE std::uint32_t shadowSlots() const {
    return lights.count() + areaSamples();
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
struct WfSurface : TreeSurface {
  float t;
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

/// AreaLights::sample over the flattened emitters.
PN_HOST_DEVICE inline bool sampleAreaLight(const SceneView& s, const Vec3& ref, float uSelect, Vec2 uPoint,
                                           AreaLightSample& out) {
  const auto shapeAt = [&s](std::uint32_t i) {
    const WfShape& shape = s.shapes[i];
    return EmitterShape{&shape.shape, &shape.worldFromObject, shape.identity != 0};
  };
  return sampleAreaEmitters(AreaEmitterView{s.emitters, s.emitterCdf, s.emitterCount, s.emitterTotal}, shapeAt, ref,
                            uSelect, uPoint, out);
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
