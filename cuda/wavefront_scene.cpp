#include "cuda/wavefront_scene.h"

#include <algorithm>
#include <cmath>

#include "cuda/wavefront_stages.h"
#include "engine/polygon_triangulate.h"
#include "engine/sampling.h"

namespace penumbra::cuda {

namespace {

constexpr int kMaxResolution = 1 << 16;  // raytrace/renderer.cpp's limits
constexpr int kMaxSpp = 1 << 20;
constexpr int kAdaptiveRounds = 4;       // raytrace/whitted.cpp

Status checkSupported(const Scene& scene, const RenderSettings& settings) {
  if (settings.integrator != "raycast" && settings.integrator != "whitted")
    return Error{"--device cuda renders --integrator raycast and whitted only, not \"" + settings.integrator +
                 "\"; use --device cpu"};
  if (!scene.csgs.empty())
    return Error{"--device cuda does not render CSG objects yet: object \"" + scene.csgs.front().name + "\" (" +
                 std::to_string(scene.csgs.size()) + " CSG object(s) in the scene); use --device cpu"};
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].diffuseTexture >= 0)
      return Error{"--device cuda does not render image textures yet: material \"" +
                   (i < scene.materialNames.size() ? scene.materialNames[i] : std::to_string(i)) +
                   "\"; use --device cpu"};
  const Camera& c = scene.camera;
  if (c.width < 1 || c.height < 1 || c.width > kMaxResolution || c.height > kMaxResolution)
    return Error{"the camera's resolution is " + std::to_string(c.width) + " x " + std::to_string(c.height) +
                 "; each side must be between 1 and " + std::to_string(kMaxResolution) + " pixels"};
  if (settings.spp < 1 || settings.spp > kMaxSpp)
    return Error{"spp is " + std::to_string(settings.spp) + "; it must be between 1 and " + std::to_string(kMaxSpp)};
  if (settings.lightSamples < 0)
    return Error{"light_samples is " + std::to_string(settings.lightSamples) + "; it must be 0 or more"};
  if (!(settings.filterRadius > 0.0f) || !std::isfinite(settings.filterRadius))
    return Error{"the filter's radius is " + std::to_string(settings.filterRadius) +
                 "; it must be a positive number of pixels (1.5 is usual)"};
  if (settings.fresnel != "exact" && settings.fresnel != "schlick")
    return Error{"fresnel is \"" + settings.fresnel + "\"; it must be exact or schlick"};
  return {};
}

/// Filter::tabulate of raytrace/filter.cpp, the same operations in the same
/// order, so the table (and every filter weight) is the CPU's bit for bit.
void tabulateFilter(WfFilter& filter, std::vector<float>& bins, std::vector<float>& cdf) {
  constexpr int kBins = WfFilter::kBins;
  const float radius = filter.radius;
  const float h = 2.0f * radius / float(kBins);
  bins.resize(kBins);
  double absSum = 0.0, integral = 0.0;
  constexpr int kSub = 16;
  for (int i = 0; i < kBins; ++i) {
    const float x0 = -radius + float(i) * h;
    bins[std::size_t(i)] = (std::fabs(filter.evaluate1D(x0)) + 4.0f * std::fabs(filter.evaluate1D(x0 + 0.5f * h)) +
                            std::fabs(filter.evaluate1D(x0 + h))) / 6.0f;
    absSum += bins[std::size_t(i)];
    for (int k = 0; k < kSub; ++k) integral += double(filter.evaluate1D(x0 + (float(k) + 0.5f) * h / kSub)) * h / kSub;
  }
  cdf = buildCdf(bins);
  filter.binWeightScale = float(double(h) * absSum / integral);
}

/// raytrace/area_lights.cpp's worldShapeArea.
float worldShapeArea(const Shape& shape, const Transform& worldFromObject) {
  const float objectArea = shapeArea(shape);
  if (worldFromObject.isIdentity()) return objectArea;
  float sum = 0.0f;
  for (int i = 0; i < 16; ++i) {
    const AreaSample s = sampleShapeArea(shape, Vec2((float(i % 4) + 0.5f) / 4.0f, (float(i / 4) + 0.5f) / 4.0f));
    sum += worldFromObject.areaScale(glm::normalize(s.normal));
  }
  return objectArea * sum / 16.0f;
}

void addTriangleEmitter(std::vector<WfEmitter>& out, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                        const Vec3& frontNormal, const Rgb& radiance) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const float area = 0.5f * glm::length(glm::cross(e1, e2));
  if (!(area > 0.0f) || !isFinite(frontNormal)) return;
  out.push_back({radiance, p0, e1, e2, frontNormal, area, kNoIndex});
}

/// AreaLights::build: emissive mesh triangles, then polygons, then shapes, chosen by power.
void buildEmitters(const Scene& scene, WavefrontScene& out) {
  const std::vector<Material>& materials = scene.materials;
  auto emissive = [&](MaterialId id) { return id < materials.size() && materials[id].isEmissive(); };
  for (const MeshInstance& mi : scene.meshInstances) {
    if (mi.mesh >= scene.meshes.size()) continue;
    const TriangleMesh& mesh = scene.meshes[mi.mesh];
    const bool identity = mi.worldFromObject.isIdentity();
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const MaterialId id = mesh.faceMaterials.empty() ? mi.material : mesh.faceMaterials[t];
      if (!emissive(id)) continue;
      const Vec3& a = mesh.positions[mesh.indices[3 * t]];
      const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
      const Vec3 objectNormal = glm::cross(b - a, c - a);
      const Vec3 n = glm::normalize(identity ? objectNormal : mi.worldFromObject.normal(objectNormal));
      if (identity) addTriangleEmitter(out.emitters, a, b, c, n, materials[id].emission);
      else
        addTriangleEmitter(out.emitters, mi.worldFromObject.point(a), mi.worldFromObject.point(b),
                           mi.worldFromObject.point(c), n, materials[id].emission);
    }
  }
  for (const Polygon& polygon : scene.polygons) {
    if (!emissive(polygon.material) || polygon.vertices.size() < 3) continue;
    const Vec3 n = polygon.normal();
    for (const TriangleIndices& tri : triangulatePolygon(polygon.vertices))
      addTriangleEmitter(out.emitters, polygon.vertices[tri[0]], polygon.vertices[tri[1]], polygon.vertices[tri[2]],
                         n, materials[polygon.material].emission);
  }
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const ShapeInstance& s = scene.shapes[i];
    if (!emissive(s.material)) continue;
    if (s.shape.kind == ShapeKind::Plane) {
      ++out.planeEmitters;
      continue;
    }
    WfEmitter e{materials[s.material].emission, Vec3(0.0f), Vec3(0.0f), Vec3(0.0f), Vec3(0.0f),
                worldShapeArea(s.shape, s.worldFromObject), std::uint32_t(i)};
    if (e.area > 0.0f && std::isfinite(e.area)) out.emitters.push_back(e);
  }
  std::vector<float> weights;
  weights.reserve(out.emitters.size());
  for (const WfEmitter& e : out.emitters) {
    const Rgb power = kPi * e.area * e.radiance;
    weights.push_back(power.x + power.y + power.z);
  }
  out.emitterCdf = buildCdf(weights);
  out.settings.emitterTotal = cdfTotal(weights);
}

/// A unit normal, or zero for a sliver (surfaceAt then faces it towards the ray, as EmbreeScene's unitOr does).
Vec3 unitOrZero(const Vec3& n) {
  const float len = glm::length(n);
  return len > 0.0f && std::isfinite(len) ? n / len : Vec3(0.0f);
}

Status buildTriangles(const Scene& scene, WavefrontScene& out) {
  const TriangleSoup soup = flattenScene(scene);
  Result<GpuBvh> bvh = buildGpuBvh(soup.vertices);
  if (!bvh) return bvh.error();
  out.bvh = std::move(bvh.value());
  out.triangles.resize(soup.size());
  for (std::size_t t = 0; t < soup.size(); ++t) {
    const TriangleSource& src = soup.sources[t];
    WfTriangle& tri = out.triangles[t];
    tri.p0 = soup.vertices[3 * t];
    tri.p1 = soup.vertices[3 * t + 1];
    tri.p2 = soup.vertices[3 * t + 2];
    tri.normals = -1;
    if (src.kind == TriangleOrigin::Polygon) {
      const Polygon& polygon = scene.polygons[src.object];
      tri.ng = polygon.normal();  // the polygon's front, whatever the triangulation (EmbreeScene::polygonSurface)
      tri.material = polygon.material;
      continue;
    }
    const MeshInstance& mi = scene.meshInstances[src.object];
    const TriangleMesh& mesh = scene.meshes[mi.mesh];
    const std::size_t f = src.primitive;
    const std::uint32_t i0 = mesh.indices[3 * f], i1 = mesh.indices[3 * f + 1], i2 = mesh.indices[3 * f + 2];
    const Vec3 objectNormal =
        glm::cross(mesh.positions[i1] - mesh.positions[i0], mesh.positions[i2] - mesh.positions[i0]);
    const bool identity = mi.worldFromObject.isIdentity();
    tri.ng = unitOrZero(identity ? objectNormal : mi.worldFromObject.normal(objectNormal));
    tri.material = mesh.faceMaterials.empty() ? mi.material : mesh.faceMaterials[f];
    if (mesh.smoothShading && !mesh.normals.empty()) {
      tri.normals = std::int32_t(out.vertexNormals.size());
      for (std::uint32_t i : {i0, i1, i2})
        out.vertexNormals.push_back(identity ? mesh.normals[i] : mi.worldFromObject.normal(mesh.normals[i]));
    }
  }
  for (const WfTriangle& tri : out.triangles)
    if (tri.material >= scene.materials.size())
      return Error{"a triangle names material " + std::to_string(tri.material) + " of " +
                   std::to_string(scene.materials.size())};
  return {};
}

}  // namespace

std::uint32_t squareSampleCountWf(int spp) {
  std::uint32_t side = std::uint32_t(std::ceil(std::sqrt(double(spp))));
  while (side * side < std::uint32_t(spp)) ++side;
  while (side > 1 && (side - 1) * (side - 1) >= std::uint32_t(spp)) --side;
  return side * side;
}

Result<WavefrontScene> prepareWavefrontScene(const Scene& scene, const RenderSettings& settings) {
  if (Status s = checkSupported(scene, settings); !s) return Error{s.message()};
  WavefrontScene out;
  if (Status s = buildTriangles(scene, out); !s) return Error{s.message()};
  for (const ShapeInstance& s : scene.shapes) {
    if (s.material >= scene.materials.size())
      return Error{"shape \"" + s.name + "\" names material " + std::to_string(s.material) + " of " +
                   std::to_string(scene.materials.size())};
    out.shapes.push_back({s.shape, s.worldFromObject, s.worldFromObject.inverse(), s.material,
                          s.worldFromObject.isIdentity() ? 1u : 0u});
  }
  out.materials = scene.materials;
  out.points = scene.lights.points;
  out.spots = scene.lights.spots;
  out.directionals = scene.lights.directionals;
  buildEmitters(scene, out);

  SceneView& v = out.settings;
  v.filter.kind = settings.filter;
  v.filter.radius = settings.filterRadius;
  if (settings.filter == FilterKind::Gaussian || settings.filter == FilterKind::Mitchell)
    tabulateFilter(v.filter, out.filterBins, out.filterCdf);
  v.camera = CameraFrame(scene.camera);
  v.seed = settings.seed;
  v.width = std::uint32_t(scene.camera.width);
  v.height = std::uint32_t(scene.camera.height);
  v.samplesPerPixel = squareSampleCountWf(settings.spp);
  const bool whitted = settings.integrator == "whitted";
  v.integrator = whitted ? WfIntegrator::Whitted : WfIntegrator::Raycast;
  v.maxDepth = whitted ? std::min(settings.maxDepth, kWavefrontMaxTreeDepth) : 0;
  v.minWeight = settings.minWeight;
  v.lightSamples = settings.lightSamples;
  v.ambient = whitted ? settings.ambient : 0.0f;
  v.fresnel = settings.fresnel == "schlick" ? FresnelMode::Schlick : FresnelMode::Exact;
  v.anyTransmissive = whitted && std::any_of(scene.materials.begin(), scene.materials.end(),
                                             [](const Material& m) { return m.hasTransmission(); })
                          ? 1u
                          : 0u;
  out.adaptiveThreshold = whitted ? settings.adaptiveThreshold : 0.0f;
  out.adaptiveRounds = out.adaptiveThreshold > 0.0f ? kAdaptiveRounds : 1;
  return Result<WavefrontScene>(std::move(out));
}

SceneView hostView(const WavefrontScene& scene) {
  return bindSceneView(scene, [](const auto& v) { return v.data(); });
}

}  // namespace penumbra::cuda
