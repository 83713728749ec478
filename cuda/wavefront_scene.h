#pragma once
// A Scene and its render settings flattened into the arrays the wavefront
// renderer's SceneView points at. Plain C++, built with and without CUDA.
#include <string>
#include <vector>

#include "cuda/bvh_build.h"
#include "cuda/wavefront_view.h"
#include "engine/scene.h"
#include "engine/settings.h"
#include "engine/status.h"

namespace penumbra::cuda {

struct WavefrontScene {
  GpuBvh bvh;
  std::vector<WfTriangle> triangles;   // by build-order id
  std::vector<Vec3> vertexNormals;     // three per smooth-shaded triangle
  std::vector<WfShape> shapes;         // Scene::shapes order
  std::vector<Material> materials;
  std::vector<PointLight> points;
  std::vector<SpotLight> spots;
  std::vector<DirectionalLight> directionals;
  std::vector<AreaEmitter> emitters;   // AreaLights::build's order
  std::vector<float> emitterCdf;
  std::vector<float> filterBins;       // kFilterBins, empty for box and tent
  std::vector<float> filterCdf;
  /// Everything but the pointers; SceneView::bind fills those.
  SceneView settings;
  int adaptiveRounds = 1;              // kWhittedAdaptiveRounds with --adaptive
  float adaptiveThreshold = 0.0f;
  std::uint32_t planeEmitters = 0;     // emissive planes, which can not be sampled (as on the CPU)
};

/// The flattened scene, or an Error for what the GPU renderer does not do
/// (CSG objects, image textures, integrators other than raycast and whitted)
/// or for settings the CPU renderer refuses too.
Result<WavefrontScene> prepareWavefrontScene(const Scene& scene, const RenderSettings& settings);

/// The view whose pointers `place` gives for each of the scene's arrays:
/// the arrays themselves on the host, their device copies for the kernels.
template <class Place>
SceneView bindSceneView(const WavefrontScene& scene, Place&& place) {
  SceneView v = scene.settings;
  v.bvhNodes = place(scene.bvh.nodes);
  v.bvhTriangles = place(scene.bvh.triangles);
  v.triangles = place(scene.triangles);
  v.vertexNormals = place(scene.vertexNormals);
  v.shapes = place(scene.shapes);
  v.shapeCount = std::uint32_t(scene.shapes.size());
  v.materials = place(scene.materials);
  v.lights.points = place(scene.points);
  v.lights.spots = place(scene.spots);
  v.lights.directionals = place(scene.directionals);
  v.lights.pointCount = std::uint32_t(scene.points.size());
  v.lights.spotCount = std::uint32_t(scene.spots.size());
  v.lights.directionalCount = std::uint32_t(scene.directionals.size());
  v.emitters = place(scene.emitters);
  v.emitterCdf = place(scene.emitterCdf);
  v.emitterCount = std::uint32_t(scene.emitters.size());
  v.filter.binValues = place(scene.filterBins);
  v.filter.cdf = place(scene.filterCdf);
  return v;
}

/// The view over `scene`'s host arrays (the host backend's view).
SceneView hostView(const WavefrontScene& scene);

}  // namespace penumbra::cuda
