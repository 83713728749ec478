#include "cuda/wavefront_scene.h"

#include <algorithm>
#include <cmath>

#include "cuda/wavefront_stages.h"
#include "engine/render_checks.h"
#include "engine/setting_names.h"
#include "engine/settings.h"
#include "shading/area_light_emitters.h"
#include "shading/filter_table.h"

namespace penumbra::cuda {

namespace {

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
  // The wavefront draws the stratified sampler's PCG streams, so that its images are the CPU's.
  if (samplerOf(settings) != SamplerKind::Stratified)
    return Error{"the sampler is " + std::string(settingName(samplerOf(settings))) +
                 "; --device cuda samples only as --sampler stratified does (the default) yet: use that, "
                 "or --device cpu"};
  // The limits raytrace's render() checks, with its messages.
  if (Status s = checkRenderSettings(scene, settings); !s) return s;
  if (Status s = checkFilterRadius(settings.filter, settings.filterRadius); !s) return s;
  return {};
}

/// AreaLights::build's emitters, in its order.
void buildEmitters(const Scene& scene, WavefrontScene& out) {
  AreaEmitterSet set = gatherAreaEmitters(scene);
  out.emitters = std::move(set.emitters);
  out.emitterCdf = std::move(set.cdf);
  out.settings.emitterTotal = set.totalWeight;
  out.planeEmitters = std::uint32_t(set.planes);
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

Result<WavefrontScene> prepareWavefrontScene(const Scene& scene, const RenderSettings& settings) {
  if (Status s = checkSupported(scene, settings); !s) return s.error();
  WavefrontScene out;
  if (Status s = buildTriangles(scene, out); !s) return s.error();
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
  if (isTabulatedFilter(settings.filter)) {
    FilterTable table = tabulateFilter(settings.filter, settings.filterRadius);
    out.filterBins = std::move(table.binValues);
    out.filterCdf = std::move(table.cdf);
    v.filter.binWeightScale = table.binWeightScale;
  }
  v.camera = CameraFrame(scene.camera);
  v.seed = settings.seed;
  v.width = std::uint32_t(scene.camera.width);
  v.height = std::uint32_t(scene.camera.height);
  v.samplesPerPixel = squareSampleCount(settings.spp);
  const bool whitted = settings.integrator == "whitted";
  v.integrator = whitted ? WfIntegrator::Whitted : WfIntegrator::Raycast;
  v.maxDepth = whitted ? std::min(settings.maxDepth, kWhittedMaxTreeDepth) : 0;
  v.minWeight = settings.minWeight;
  v.lightSamples = settings.lightSamples;
  v.ambient = whitted ? settings.ambient : 0.0f;
  v.fresnel = settings.fresnel;
  v.anyTransmissive = whitted && std::any_of(scene.materials.begin(), scene.materials.end(),
                                             [](const Material& m) { return m.hasTransmission(); })
                          ? 1u
                          : 0u;
  out.adaptiveThreshold = whitted ? settings.adaptiveThreshold : 0.0f;
  out.adaptiveRounds = out.adaptiveThreshold > 0.0f ? kWhittedAdaptiveRounds : 1;
  return Result<WavefrontScene>(std::move(out));
}

SceneView hostView(const WavefrontScene& scene) {
  return bindSceneView(scene, [](const auto& v) { return v.data(); });
}

}  // namespace penumbra::cuda
