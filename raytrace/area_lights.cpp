#include "raytrace/area_lights.h"

#include <spdlog/spdlog.h>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace penumbra {

namespace {

/// sampleUniformTriangle (engine/sampling.h) as selects rather than a branch:
/// which of u.x, u.y is smaller is a coin toss per sample, and the branch's
/// mispredictions also throw away the neighbouring lanes' work in flight.
/// The same operations on the same values, so the same bits. (Written with
/// SSE because the compiler turns plain selects back into the branch.)
Vec3 uniformTriangleBarycentrics(Vec2 u) {
#if defined(__SSE2__)
  const __m128 x = _mm_set_ss(u.x), y = _mm_set_ss(u.y);
  const __m128 xSmaller = _mm_cmplt_ss(x, y);
  const __m128 half = _mm_mul_ss(_mm_min_ss(x, y), _mm_set_ss(0.5f));  // exact, as x / 2 is
  const auto select = [&](__m128 ifSmaller, __m128 otherwise) {
    return _mm_or_ps(_mm_and_ps(xSmaller, ifSmaller), _mm_andnot_ps(xSmaller, otherwise));
  };
  const float b0 = _mm_cvtss_f32(select(half, _mm_sub_ss(x, half)));
  const float b1 = _mm_cvtss_f32(select(_mm_sub_ss(y, half), half));
#else
  const bool xSmaller = u.x < u.y;
  const float half = (xSmaller ? u.x : u.y) / 2.0f;
  const float b0 = xSmaller ? half : u.x - half;
  const float b1 = xSmaller ? u.y - half : half;
#endif
  return Vec3(b0, b1, 1.0f - b0 - b1);
}

}  // namespace

AreaLights AreaLights::build(const Scene& scene) {
  AreaLights lights;
  lights.scene_ = &scene;
  lights.set_ = gatherAreaEmitters(scene);
  if (lights.set_.planes > 0)
    spdlog::warn("{} emissive plane(s) can not be sampled as area lights (infinite area); they light the scene "
                 "only where rays see them directly",
                 lights.set_.planes);
  return lights;
}

bool AreaLights::sample(const Vec3& ref, float uSelect, Vec2 uPoint, AreaLightSample& out) const {
  const AreaEmitterView lights = set_.view();
  if (lights.count == 0) return false;
  const Distribution1DView choice{lights.cdf, int(lights.count), lights.totalWeight};
  float selectPdf;
  const int index = choice.sample(uSelect, selectPdf);
  const AreaEmitter& e = lights.emitters[index];
  if (e.shape != kTriangleEmitter) {
    const auto shapeAt = [this](std::uint32_t i) {
      const ShapeInstance& s = scene_->shapes[i];
      return EmitterShape{&s.shape, &s.worldFromObject, s.worldFromObject.isIdentity()};
    };
    return sampleAreaEmitters(lights, shapeAt, ref, uSelect, uPoint, out);
  }
  // sampleAreaEmitters' triangle case (raytrace/area_light_sampling.h), the
  // same expressions but for the branch-free barycentrics; the equality is
  // tests/raytrace/area_lights_test.cpp's to keep.
  const Vec3 b = uniformTriangleBarycentrics(uPoint);
  out.p = e.p0 + b.y * e.e1 + b.z * e.e2;
  out.n = e.n;
  const float pdfArea = 1.0f / e.area;
  const Vec3 toRef = ref - out.p;
  const float distanceSquared = glm::dot(toRef, toRef);
  const float cosLight = glm::dot(out.n, toRef) / std::sqrt(distanceSquared);
  if (!(cosLight > 0.0f) || !(pdfArea > 0.0f)) return false;
  out.radiance = e.radiance;
  out.pdf = selectPdf * pdfArea * distanceSquared / cosLight;
  out.emitter = std::uint32_t(index);
  return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

}  // namespace penumbra
