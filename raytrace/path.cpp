// The reference path tracer: unbiased Monte Carlo estimates of the rendering
// equation over the same materials as the Whitted tracer. Lambertian
// diffuse, the normalised Phong lobe, mirrors and smooth dielectrics; next-
// event estimation (shading/light_sampling.h, shared with the other
// integrators) towards every delta light and one point on the area lights,
// the latter combined with BSDF sampling by multiple importance sampling
// (Veach's power heuristic); Russian roulette once a path's throughput falls
// below one.
//
//   setting       meaning here
//   spp           paths per pixel (render.sampler: how they are spread; sobol unless told)
//   maxDepth      bounces a path may take (set it high for a reference)
//   lightSamples  ignored: one light sample per bounce
//
// Each hit chooses one lobe in proportion to its reflectance, so the
// estimator stays unbiased for any mix. The smooth lobes (mirror, dielectric)
// are deltas: light sampling can not find them, so emission seen after them
// counts in full. Shadow rays are blocked by glass: light through glass
// arrives by paths.
#include <algorithm>

#include "engine/rng.h"
#include "engine/sampling.h"
#include "raytrace/area_lights.h"
#include "raytrace/camera_sample.h"
#include "raytrace/embree_scene.h"
#include "raytrace/integrator.h"
#include "shading/dielectric.h"
#include "shading/light_sampling.h"
#include "shading/media_stack.h"
#include "shading/phong.h"

namespace penumbra {

namespace {

/// Bounces before Russian roulette may end a path.
constexpr int kRouletteStart = 3;

/// The direction `local` (z-up) around unit n.
Vec3 toWorld(const Vec3& local, const Vec3& n) {
  Vec3 t, b;
  orthonormalBasis(n, t, b);
  return local.x * t + local.y * b + local.z * n;
}

class PathIntegrator final : public Integrator {
 public:
  const char* name() const override { return "path"; }
  Status prepare(const RenderContext& context, Stats& stats) override;
  void renderTile(const TileContext& tile, TileBuffer& out) const override;

 private:
  Rgb tracePath(const RenderContext& context, const Ray& primary, const RayHit& primaryHit, PixelSampler& sampler,
                RayCounters& rays) const;
};

Status PathIntegrator::prepare(const RenderContext& context, Stats& stats) {
  stats.set("path.emitter_triangles", std::int64_t(context.areaLights->triangleCount()));
  stats.set("path.emitter_shapes", std::int64_t(context.areaLights->size() - context.areaLights->triangleCount()));
  return {};
}

void PathIntegrator::renderTile(const TileContext& tile, TileBuffer& out) const {
  const RenderContext& context = *tile.render;
  const TileRect& r = tile.rect;
  const std::uint32_t width = std::uint32_t(context.scene->camera.width);
  for (int by = r.y0; by < r.y1; by += 4)
    for (int bx = r.x0; bx < r.x1; bx += 4) {
      const PixelBlock block(bx, by, r);
      for (std::uint32_t s = tile.sampleBegin; s < tile.sampleEnd; ++s) {
        CameraPacket camera(*context.camera, *context.filter, context.sampler, context.settings.seed,
                            int(width), block, s, context.samplesPerPixel);
        RayHit hits[16];
        context.embree->intersect16(camera.rays, block.inside, hits, Coherence::Coherent);
        out.rays.primary += std::uint64_t(block.lanes);
        for (int i = 0; i < 16; ++i)
          if (block.inside[i])
            out.film.addSample(block.px[i], block.py[i],
                               tracePath(context, camera.rays[i], hits[i], camera.samplers[i], out.rays), camera.weights[i]);
      }
    }
}

Rgb PathIntegrator::tracePath(const RenderContext& context, const Ray& primary, const RayHit& primaryHit,
                              PixelSampler& sampler, RayCounters& rays) const {
  const EmbreeScene& embree = *context.embree;
  const AreaLights& areaLights = *context.areaLights;
  const Lights& lights = context.scene->lights;
  const DeltaLightView delta{lights.points.data(),          lights.spots.data(),
                             lights.directionals.data(),    std::uint32_t(lights.points.size()),
                             std::uint32_t(lights.spots.size()), std::uint32_t(lights.directionals.size())};
  const auto sampleArea = [&areaLights](const Vec3& p, float uSelect, Vec2 uPoint, AreaLightSample& out) {
    return areaLights.sample(p, uSelect, uPoint, out);
  };
  const std::vector<Material>& materials = context.scene->materials;
  const int maxDepth = context.settings.maxDepth;
  Rgb radiance(0.0f), beta(1.0f);
  Ray ray = primary;
  RayHit hit = primaryHit;
  MediaStack media;
  bool specular = true;  // the last bounce was a delta lobe (or the camera)
  float bsdfPdf = 0.0f;  // solid-angle density of the last direction, for MIS
  Vec3 lastPoint(0.0f);

  for (int depth = 0;; ++depth) {
    if (depth > 0) {
      embree.intersect(ray, hit);
      ++rays.secondary;
    }
    if (!hit.hit()) break;
    const SurfaceHit h = embree.surface(ray, hit);
    const Material& m = materials[h.material];
    const Rgb sigma = media.absorption();
    if (maxComponent(sigma) > 0.0f) {
      const float distance = h.t * glm::length(ray.direction);
      beta *= Rgb(std::exp(-sigma.x * distance), std::exp(-sigma.y * distance), std::exp(-sigma.z * distance));
    }
    if (h.frontFace && m.isEmissive()) {
      const float w = specular ? 1.0f : powerHeuristic(1, bsdfPdf, 1, areaLights.pdf(h, lastPoint));
      radiance += beta * m.emission * w;
    }
    if (depth >= maxDepth) break;

    const float side = h.frontFace ? 1.0f : -1.0f;
    const Vec3 ng = side * h.ng, n = side * h.ns;
    const Vec3 d = glm::normalize(ray.direction);
    const Vec3 wo = -d;
    Material local = m;
    local.diffuse = m.diffuseAt(h.p, h.ng, h.uv, context.scene->textures);

    // Lobe choice by reflectance: diffuse, Phong, mirror, dielectric.
    const float pDiffuse = maxComponent(local.diffuse);
    const float pPhong = m.hasSpecular() ? maxComponent(m.specular) : 0.0f;
    const float pMirror = maxComponent(m.mirror);
    const float pGlass = m.hasTransmission() ? 1.0f : 0.0f;
    const float pSum = pDiffuse + pPhong + pMirror + pGlass;
    if (pSum <= 0.0f) break;
    const float qDiffuse = pDiffuse / pSum, qPhong = pPhong / pSum, qMirror = pMirror / pSum;
    const float qSmooth = qDiffuse + qPhong;  // the part light sampling can find
    const float cosO = glm::dot(n, wo);
    // The density BSDF sampling gives to wi over the smooth lobes, lobe choice included.
    auto smoothPdf = [&](const Vec3& wi) {
      float pdf = qDiffuse * cosineHemispherePdf(glm::dot(n, wi));
      if (qPhong > 0.0f) {
        const float cosAlpha = glm::dot(reflectDirection(d, n), wi);
        if (cosAlpha > 0.0f)
          pdf += qPhong * (m.shininess + 1.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, m.shininess);
      }
      return pdf;
    };

    // Next-event estimation on the smooth lobes: every delta light, and one
    // area-light sample weighed against BSDF sampling.
    if (qSmooth > 0.0f && cosO > 0.0f) {
      const auto reflected = [&](const Vec3& wi) { return reflectedLight(local, n, ng, wo, wi); };
      const auto unblocked = [&](const LightContribution& c) {
        if (!worthTracing(c)) return false;
        ++rays.shadow;
        return !embree.occluded(shadowRay(offsetRayOrigin(h.p, h.pError, h.ng, c.wi), c.target, c.towardsPoint));
      };
      for (std::uint32_t k = 0; k < delta.count(); ++k) {
        const LightContribution c = sampleDeltaLight(delta, k, h.p, reflected);
        if (unblocked(c)) radiance += beta * c.contribution;
      }
      if (!areaLights.empty()) {
        const float uSelect = sampler.next1D();
        const Vec2 uPoint = sampler.next2D();
        const LightContribution c = sampleAreaLightSlot(sampleArea, h.p, uSelect, uPoint, 1, reflected);
        if (unblocked(c)) radiance += beta * c.contribution * powerHeuristic(1, c.pdf, 1, smoothPdf(c.wi));
      }
    }

    // BSDF sampling: the next direction.
    const float u = sampler.next1D();
    const Vec2 uDirection = sampler.next2D();
    const float u1 = uDirection.x, u2 = uDirection.y;
    Vec3 wi;
    if (u < qSmooth) {
      if (cosO <= 0.0f) break;
      if (u < qDiffuse) {
        wi = toWorld(sampleCosineHemisphere(Vec2(u1, u2)), n);
      } else {
        const float cosAlpha = std::pow(u1, 1.0f / (m.shininess + 1.0f));
        const float sinAlpha = std::sqrt(std::max(0.0f, 1.0f - cosAlpha * cosAlpha));
        const float phi = 2.0f * kPi * u2;
        wi = toWorld(Vec3(sinAlpha * std::cos(phi), sinAlpha * std::sin(phi), cosAlpha), reflectDirection(d, n));
      }
      const float cosI = glm::dot(n, wi);
      if (cosI <= 0.0f || glm::dot(ng, wi) <= 0.0f) break;
      bsdfPdf = smoothPdf(wi);
      if (!(bsdfPdf > 0.0f)) break;
      beta *= phongBrdf(local, n, wo, wi) * (cosI / bsdfPdf);
      specular = false;
    } else if (u < qSmooth + qMirror) {
      wi = reflectDirection(d, n);
      beta *= m.mirror / qMirror;
      specular = true;
    } else {
      const float qGlass = 1.0f - qSmooth - qMirror;
      const bool entering = h.frontFace;
      const float etaI = media.iorHere(m.ior, entering);
      const float etaT = media.iorBeyond(h.material, m.ior, entering);
      Vec3 t;
      const bool refracts = refractDirection(d, n, etaI, etaT, t);
      const float f = refracts ? fresnelDielectric(std::clamp(cosO, 0.0f, 1.0f), etaI, etaT) : 1.0f;
      if (u1 < f) {
        wi = reflectDirection(d, n);
        beta /= qGlass;
      } else {
        wi = t;
        // Radiance is compressed into the denser medium's smaller solid angle.
        beta *= m.transmission * ((etaI * etaI) / (etaT * etaT) / qGlass);
        media.cross(Medium{h.material, m.ior, m.absorption}, entering);
      }
      specular = true;
    }
    lastPoint = h.p;
    ray = Ray{offsetRayOrigin(h.p, h.pError, h.ng, wi), 0.0f, wi, kInfinity};

    if (depth + 1 >= kRouletteStart) {
      const float survive = std::min(1.0f, maxComponent(beta));
      if (survive <= 0.0f || sampler.next1D() >= survive) break;
      beta /= survive;
    }
  }
  return radiance;
}

}  // namespace

std::unique_ptr<Integrator> makePathIntegrator() { return std::make_unique<PathIntegrator>(); }

}  // namespace penumbra
