// The reference path tracer: unbiased Monte Carlo estimates of the rendering
// equation over the same materials as the Whitted tracer. Lambertian
// diffuse, the normalised Phong lobe, mirrors and smooth dielectrics; next-
// event estimation towards emissive triangles combined with BSDF sampling by
// multiple importance sampling (Veach's power heuristic); Russian roulette
// once a path's throughput falls below one.
//
//   setting       meaning here
//   spp           paths per pixel, stratified at the film
//   maxDepth      bounces a path may take (set it high for a reference)
//   lightSamples  ignored: one light sample per bounce
//
// Each hit chooses one lobe in proportion to its reflectance, so the
// estimator stays unbiased for any mix. The smooth lobes (mirror, dielectric)
// are deltas: light sampling can not find them, so emission seen after them
// counts in full. Emissive analytic shapes are not in the light table: paths
// find them by BSDF sampling alone (weight 1), which is still unbiased.
// Shadow rays are blocked by glass: light through glass arrives by paths.
#include <algorithm>
#include <unordered_map>

#include "engine/polygon_triangulate.h"
#include "engine/rng.h"
#include "engine/sampling.h"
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

struct Emitter {
  Vec3 p0, e1, e2, n;
  float area;
  Rgb radiance;
};

std::uint64_t emitterKey(SurfaceKind kind, std::uint32_t object, std::uint32_t primitive) {
  return (std::uint64_t(kind) << 62) | (std::uint64_t(object) << 32) | primitive;
}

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
  Rgb tracePath(const RenderContext& context, const Ray& primary, const RayHit& primaryHit, Pcg32& rng,
                RayCounters& rays) const;
  /// Solid-angle density with which light sampling from ref picks the point of h.
  float lightPdf(const SurfaceHit& h, const Vec3& ref) const;

  std::vector<Emitter> emitters_;
  std::vector<float> cdf_;
  std::unordered_map<std::uint64_t, std::uint32_t> emitterOf_;
};

Status PathIntegrator::prepare(const RenderContext& context, Stats& stats) {
  const Scene& scene = *context.scene;
  auto add = [&](std::uint64_t key, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n, const Rgb& le) {
    const float area = 0.5f * glm::length(glm::cross(b - a, c - a));
    if (!(area > 0.0f)) return;
    emitterOf_[key] = std::uint32_t(emitters_.size());
    emitters_.push_back({a, b - a, c - a, n, area, le});
  };
  for (std::size_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstance& mi = scene.meshInstances[i];
    const TriangleMesh& mesh = scene.meshes[mi.mesh];
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const MaterialId id = mesh.faceMaterials.empty() ? mi.material : mesh.faceMaterials[t];
      if (!scene.materials[id].isEmissive()) continue;
      const Vec3 a = mi.worldFromObject.point(mesh.positions[mesh.indices[3 * t]]);
      const Vec3 b = mi.worldFromObject.point(mesh.positions[mesh.indices[3 * t + 1]]);
      const Vec3 c = mi.worldFromObject.point(mesh.positions[mesh.indices[3 * t + 2]]);
      const Vec3 objectNormal = glm::cross(mesh.positions[mesh.indices[3 * t + 1]] - mesh.positions[mesh.indices[3 * t]],
                                           mesh.positions[mesh.indices[3 * t + 2]] - mesh.positions[mesh.indices[3 * t]]);
      add(emitterKey(SurfaceKind::Mesh, std::uint32_t(i), std::uint32_t(t)), a, b, c,
          glm::normalize(mi.worldFromObject.normal(objectNormal)), scene.materials[id].emission);
    }
  }
  for (std::size_t i = 0; i < scene.polygons.size(); ++i) {
    const Polygon& polygon = scene.polygons[i];
    if (!scene.materials[polygon.material].isEmissive() || polygon.vertices.size() < 3) continue;
    std::uint32_t t = 0;
    for (const TriangleIndices& tri : triangulatePolygon(polygon.vertices))
      add(emitterKey(SurfaceKind::Polygon, std::uint32_t(i), t++), polygon.vertices[tri[0]], polygon.vertices[tri[1]],
          polygon.vertices[tri[2]], polygon.normal(), scene.materials[polygon.material].emission);
  }
  std::vector<float> weights;
  for (const Emitter& e : emitters_) weights.push_back(maxComponent(e.radiance) * e.area);
  if (!emitters_.empty()) cdf_ = buildCdf(weights);
  stats.set("path.emitter_triangles", std::int64_t(emitters_.size()));
  return {};
}

float PathIntegrator::lightPdf(const SurfaceHit& h, const Vec3& ref) const {
  const auto it = emitterOf_.find(emitterKey(h.kind, h.object, h.primitive));
  if (it == emitterOf_.end()) return 0.0f;
  const Emitter& e = emitters_[it->second];
  const Vec3 d = h.p - ref;
  const float d2 = glm::dot(d, d);
  const float cosLight = std::abs(glm::dot(e.n, d)) / std::sqrt(d2);
  if (cosLight <= 0.0f) return 0.0f;
  return (cdf_[it->second + 1] - cdf_[it->second]) / e.area * d2 / cosLight;
}

void PathIntegrator::renderTile(const TileContext& tile, TileBuffer& out) const {
  const RenderContext& context = *tile.render;
  const TileRect& r = tile.rect;
  const std::uint32_t width = std::uint32_t(context.scene->camera.width);
  for (int by = r.y0; by < r.y1; by += 4)
    for (int bx = r.x0; bx < r.x1; bx += 4) {
      const PixelBlock block(bx, by, r);
      for (std::uint32_t s = tile.sampleBegin; s < tile.sampleEnd; ++s) {
        CameraPacket camera(*context.camera, *context.filter, context.settings.seed, int(width), block, s,
                            context.samplesPerPixel);
        RayHit hits[16];
        context.embree->intersect16(camera.rays, block.inside, hits, Coherence::Coherent);
        out.rays.primary += std::uint64_t(block.lanes);
        for (int i = 0; i < 16; ++i)
          if (block.inside[i])
            out.film.addSample(block.px[i], block.py[i],
                               tracePath(context, camera.rays[i], hits[i], camera.rngs[i], out.rays), camera.weights[i]);
      }
    }
}

Rgb PathIntegrator::tracePath(const RenderContext& context, const Ray& primary, const RayHit& primaryHit, Pcg32& rng,
                              RayCounters& rays) const {
  const EmbreeScene& embree = *context.embree;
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
      const float w = specular ? 1.0f : powerHeuristic(1, bsdfPdf, 1, lightPdf(h, lastPoint));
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

    // Next-event estimation on the smooth lobes.
    if (qSmooth > 0.0f && !emitters_.empty() && cosO > 0.0f) {
      const Distribution1DView dist{cdf_.data(), int(emitters_.size()), 1.0f};
      float select;
      const Emitter& e = emitters_[std::size_t(dist.sample(rng.nextFloat(), select))];
      const float ux = rng.nextFloat(), uy = rng.nextFloat();
      const Vec3 b = sampleUniformTriangle(Vec2(ux, uy));
      const Vec3 p = e.p0 + b.y * e.e1 + b.z * e.e2;
      const Vec3 toLight = p - h.p;
      const float d2 = glm::dot(toLight, toLight);
      const Vec3 wi = toLight / std::sqrt(d2);
      const float cosLight = -glm::dot(e.n, wi);
      const float cosSurface = glm::dot(n, wi);
      if (cosLight > 0.0f && cosSurface > 0.0f && glm::dot(ng, wi) > 0.0f) {
        const float pdfLight = select / e.area * d2 / cosLight;
        const Vec3 origin = offsetRayOrigin(h.p, h.pError, h.ng, wi);
        ++rays.shadow;
        if (!embree.occluded(shadowRay(origin, p, true))) {
          const Rgb f = phongBrdf(local, n, wo, wi);
          radiance += beta * f * e.radiance * (cosSurface / pdfLight * powerHeuristic(1, pdfLight, 1, smoothPdf(wi)));
        }
      }
    }

    // BSDF sampling: the next direction.
    const float u = rng.nextFloat();
    const float u1 = rng.nextFloat(), u2 = rng.nextFloat();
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
      if (survive <= 0.0f || rng.nextFloat() >= survive) break;
      beta /= survive;
    }
  }
  return radiance;
}

}  // namespace

std::unique_ptr<Integrator> makePathIntegrator() { return std::make_unique<PathIntegrator>(); }

}  // namespace penumbra
