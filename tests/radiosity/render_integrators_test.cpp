// The radiosity solution through the ray tracer: the display integrator's
// radiance against closed forms, `radiosity -o` against `render --integrator
// radiosity`, and both the display and the hybrid against the path tracer on
// the diffuse Cornell box (mean radiance per wall within 3%, closer as the
// elements shrink). The path-traced reference is rendered once (~10 s on two
// cores, Release); the whole suite stays well under a minute.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "engine/scene_loader.h"
#include "radiosity/render_integrators.h"
#include "raytrace/embree_scene.h"

namespace penumbra {
namespace {

constexpr int kResolution = 48;
const char* const kWalls[] = {"floor", "ceiling", "back_wall", "green_wall", "red_wall"};

Scene cornellBox(int resolution) {
  Diagnostics diagnostics;
  Result<Scene> scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  Scene s = std::move(scene.value());
  s.camera.width = s.camera.height = resolution;
  return s;
}

double luminance(const Rgb& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

/// Per wall, the pixels whose centre ray, and the centre rays of its eight
/// neighbours, all hit that wall: away from edges, where filters mix walls.
std::map<std::string, std::vector<int>> wallPixels(const Scene& scene) {
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  EXPECT_TRUE(embree.ok());
  const CameraFrame frame(scene.camera);
  const int w = scene.camera.width, h = scene.camera.height;
  std::vector<int> polygon(std::size_t(w) * h, -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Ray ray = frame.generate(x + 0.5f, y + 0.5f);
      RayHit hit;
      if (!embree.value()->intersect(ray, hit)) continue;
      const SurfaceHit s = embree.value()->surface(ray, hit);
      if (s.kind == SurfaceKind::Polygon) polygon[y * w + x] = int(s.object);
    }
  std::map<std::string, std::vector<int>> pixels;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const int id = polygon[y * w + x];
      bool interior = id >= 0;
      for (int dy = -1; dy <= 1 && interior; ++dy)
        for (int dx = -1; dx <= 1; ++dx) interior = interior && polygon[(y + dy) * w + x + dx] == id;
      if (interior) pixels[scene.polygons[id].name].push_back(y * w + x);
    }
  return pixels;
}

std::map<std::string, double> wallMeans(const Image& image, const std::map<std::string, std::vector<int>>& pixels) {
  std::map<std::string, double> means;
  for (const auto& [wall, list] : pixels) {
    double sum = 0.0;
    for (int p : list) sum += luminance(image.pixels[p]);
    means[wall] = sum / double(list.size());
  }
  return means;
}

RenderOptions quiet(const Scene& scene, const std::string& integrator, int spp) {
  RenderOptions o;
  o.settings = scene.render;
  o.settings.integrator = integrator;
  o.settings.spp = spp;
  o.showProgress = false;
  o.integratorFactory = radiosityIntegratorFactory();
  return o;
}

/// The path-traced wall means: 256 spp, Russian roulette after a few bounces and no depth cut to speak of.
const std::map<std::string, double>& pathReference() {
  static const std::map<std::string, double> means = [] {
    const Scene scene = cornellBox(kResolution);
    RenderOptions o = quiet(scene, "path", 256);
    o.settings.maxDepth = 200;
    const auto start = std::chrono::steady_clock::now();
    Result<RenderOutput> out = render(scene, o);
    EXPECT_TRUE(out.ok()) << out.error().message;
    std::printf("  path reference: %.1f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return wallMeans(out->image, wallPixels(scene));
  }();
  return means;
}

SharedRadiosity solveCornell(double maxElementArea, bool keepMatrix) {
  const Scene scene = cornellBox(kResolution);
  RadiosityOptions o;
  o.settings.maxElementArea = maxElementArea;
  o.settings.formFactors = FormFactorKind::Analytic;
  o.settings.solver = SolverKind::GaussSeidel;
  o.settings.tolerance = 1e-7;
  o.settings.maxIterations = 10000;
  o.keepMatrix = keepMatrix;
  Diagnostics diagnostics;
  Result<RadiosityResult> r = solveRadiosity(scene, o, diagnostics);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return std::make_shared<const RadiosityResult>(std::move(r.value()));
}

/// The largest relative difference of a wall mean from the path tracer's, and their mean.
std::pair<double, double> compareWithPath(const std::map<std::string, double>& means, const char* label) {
  const std::map<std::string, double>& reference = pathReference();
  double largest = 0.0, total = 0.0;
  for (const char* wall : kWalls) {
    EXPECT_TRUE(means.contains(wall) && reference.contains(wall)) << wall;
    const double error = std::abs(means.at(wall) / reference.at(wall) - 1.0);
    std::printf("  %-10s %-10s path %.4f here %.4f  %+.2f%%\n", label, wall, reference.at(wall), means.at(wall),
                100.0 * (means.at(wall) / reference.at(wall) - 1.0));
    largest = std::max(largest, error);
    total += error;
  }
  return {largest, total / std::size(kWalls)};
}

TEST(PathTracerValidation, RadiosityDisplayMatchesPerWallAndConvergesWithElementSize) {
  const Scene scene = cornellBox(kResolution);
  const auto pixels = wallPixels(scene);
  for (const char* wall : kWalls) EXPECT_GE(pixels.at(wall).size(), 20u) << wall;
  std::pair<double, double> errors[2];
  const double areas[2] = {20000.0, 1250.0};  // 131 and 1674 elements
  for (int k = 0; k < 2; ++k) {
    const SharedRadiosity solved = solveCornell(areas[k], false);
    Result<RenderOutput> out = renderRadiositySolution(scene, solved, quiet(scene, "radiosity", 4));
    ASSERT_TRUE(out.ok()) << out.error().message;
    errors[k] = compareWithPath(wallMeans(out->image, pixels), k == 0 ? "coarse" : "fine");
    std::printf("  %zu elements: largest wall error %.2f%%, mean %.2f%%\n", solved->mesh.size(), 100 * errors[k].first,
                100 * errors[k].second);
  }
  // Measured (Release, 2 cores): 131 elements, walls +3.4% to -8.2% (mean 4.4%); 1674 elements, +0.3% to
  // -1.3% (mean 0.9%). Before elements straddling the blocks' footprints and the light's rim solved for their
  // open part (radiosity/open_area.h) they leaked light (-5.7..-11.6% and -0.9..-2.1%); what is left is the
  // display's vertex averaging and Gouraud interpolation across those edges, falling with the element size.
  EXPECT_LT(errors[1].first, 0.03);
  EXPECT_LT(errors[1].second, 0.5 * errors[0].second);
  EXPECT_LT(errors[1].first, 0.5 * errors[0].first);
}

TEST(PathTracerValidation, HybridOnTheDiffuseBoxCountsDirectLightOnce) {
  const Scene scene = cornellBox(kResolution);
  RenderOptions o = quiet(scene, "hybrid", 16);
  o.integratorFactory = radiosityIntegratorFactory(solveCornell(2500.0, true));
  o.settings.lightSamples = 4;
  Result<RenderOutput> out = render(scene, o);
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(std::get<std::string>(*out->stats.find("render.integrator")), "hybrid");
  // Direct light is about half of what the walls reflect: counting it twice would miss by some 50%. Measured:
  // +0.3% to -0.6% on the directly lit walls, -1.1% on the ceiling (all indirect; -3.2% before the open-area
  // restriction, radiosity/open_area.h).
  const std::pair<double, double> errors = compareWithPath(wallMeans(out->image, wallPixels(scene)), "hybrid");
  EXPECT_LT(errors.first, 0.02);
  EXPECT_LT(errors.second, 0.015);
}

/// The hybrid over a hierarchical solution (no F: H_ind comes from its links,
/// radiosity/hierarchical.h) against the hybrid over the dense one, per wall.
/// Both trace the same shadow rays (same seed), so they differ only by H_ind:
/// the two solutions' B differ per wall by up to 2 % (bench/radiosity_hierarchical.md),
/// and the indirect part is about half of what the walls show, so 1.5 % per wall.
TEST(PathTracerValidation, HybridOnAHierarchicalSolutionMatchesTheDenseOnes) {
  Scene scene = cornellBox(kResolution);
  RenderOptions o = quiet(scene, "hybrid", 16);
  o.settings.lightSamples = 4;
  o.integratorFactory = radiosityIntegratorFactory(solveCornell(2500.0, true));
  Result<RenderOutput> dense = render(scene, o);
  ASSERT_TRUE(dense.ok()) << dense.error().message;
  // The integrator's own solve, as `penumbra render --integrator hybrid` makes it.
  scene.radiosity.solver = SolverKind::Hierarchical;
  scene.radiosity.maxElementArea = 2500.0;
  scene.radiosity.tolerance = 1e-6;
  o.integratorFactory = radiosityIntegratorFactory();
  Result<RenderOutput> hierarchical = render(scene, o);
  ASSERT_TRUE(hierarchical.ok()) << hierarchical.error().message;
  EXPECT_EQ(std::get<std::string>(*hierarchical->stats.find("radiosity.solver.name")), "hierarchical");
  const auto pixels = wallPixels(scene);
  const std::map<std::string, double> d = wallMeans(dense->image, pixels), h = wallMeans(hierarchical->image, pixels);
  for (const char* wall : kWalls) {
    std::printf("  hybrid %-10s dense %.4f hierarchical %.4f  %+.2f%%\n", wall, d.at(wall), h.at(wall),
                100.0 * (h.at(wall) / d.at(wall) - 1.0));
    EXPECT_NEAR(h.at(wall), d.at(wall), 0.015 * d.at(wall)) << wall;
  }
}

TEST(RenderIntegrators, RadiosityShowsALoneEmitterAtItsRadiance) {
  Scene scene;
  scene.camera.eye = Vec3(0, 0, 5);
  scene.camera.lookAt = Vec3(0, 0, 0);
  scene.camera.width = scene.camera.height = 16;
  scene.camera.fovY = radians(30.0f);
  Material lamp;
  lamp.emission = Rgb(2, 3, 4);
  const MaterialId id = scene.addMaterial("lamp", lamp);
  scene.polygons.push_back({{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, id, "lamp"});
  scene.radiosity.maxElementArea = 0.5;
  RenderOptions o = quiet(scene, "radiosity", 4);
  Result<RenderOutput> out = render(scene, o);
  ASSERT_TRUE(out.ok()) << out.error().message;
  // Alone, B = E = pi L_e, shown as B / pi; the view's corners see nothing (tan 15 deg * 5 > 1 only near the edge).
  const Rgb centre = out->image.at(8, 8);
  EXPECT_NEAR(centre.x, 2.0f, 1e-5f);
  EXPECT_NEAR(centre.y, 3.0f, 1e-5f);
  EXPECT_NEAR(centre.z, 4.0f, 1e-5f);
  EXPECT_EQ(out->image.at(0, 0).x, 0.0f);
  EXPECT_GT(out->stats.number("radiosity.mesh.elements"), 4.0);
}

TEST(RenderIntegrators, RadiosityOutputIsTheRenderIntegratorsImage) {
  Scene scene = cornellBox(24);
  scene.radiosity.maxElementArea = 20000;
  scene.radiosity.hemicubeResolution = 64;
  // What `penumbra radiosity -o` does: solve, then show that solution.
  RadiosityOptions ro;
  ro.settings = scene.radiosity;
  ro.seed = scene.render.seed;
  Diagnostics diagnostics;
  Result<RadiosityResult> solved = solveRadiosity(scene, ro, diagnostics);
  ASSERT_TRUE(solved.ok());
  Result<RenderOutput> a = renderRadiositySolution(
      scene, std::make_shared<const RadiosityResult>(std::move(solved.value())), quiet(scene, "radiosity", 4));
  // What `penumbra render --integrator radiosity` does: the integrator solves in prepare().
  Result<RenderOutput> b = render(scene, quiet(scene, "radiosity", 4));
  ASSERT_TRUE(a.ok() && b.ok());
  float largest = 0.0f, brightest = 0.0f;
  for (std::size_t p = 0; p < a->image.pixels.size(); ++p) {
    largest = std::max(largest, maxComponent(glm::abs(a->image.pixels[p] - b->image.pixels[p])));
    brightest = std::max(brightest, maxComponent(a->image.pixels[p]));
  }
  EXPECT_GT(brightest, 1.0f);
  EXPECT_EQ(largest, 0.0f);
}

/// Inside a closed box whose walls, like the sphere inside it, emit L_e = 1 and
/// reflect rho = 0.5, every element's B is E / (1 - rho) (hemicube rows sum to 1
/// in a closed enclosure), so the display shows L_e / (1 - rho) = 2 everywhere,
/// the sphere included: its hits lie on the curved surface, off its facets.
TEST(RenderIntegrators, RadiosityShowsAnalyticSpheresInAFurnace) {
  Scene scene;
  Material glow;
  glow.diffuse = Rgb(0.5f);
  glow.emission = Rgb(1.0f);
  const MaterialId id = scene.addMaterial("glow", glow);
  for (int axis = 0; axis < 3; ++axis)
    for (const float side : {-2.0f, 2.0f}) {
      // The wall at coordinate `side` on `axis`, wound to face the box's centre.
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::vector<Vec3> wall(4, Vec3(0.0f));
      const float corners[4][2] = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
      for (int k = 0; k < 4; ++k) {
        wall[k][axis] = side;
        wall[k][u] = corners[k][0];
        wall[k][v] = corners[k][1];
      }
      if (side > 0.0f) std::swap(wall[1], wall[3]);
      scene.polygons.push_back({wall, id, "wall"});
      ASSERT_LT(scene.polygons.back().normal()[axis] * side, 0.0f);
    }
  scene.shapes.push_back({Sphere{Vec3(0.0f), 0.8f}, Transform(), id, "ball"});
  scene.camera.eye = Vec3(0, 0, 1.9f);
  scene.camera.lookAt = Vec3(0, 0, 0);
  scene.camera.width = scene.camera.height = 24;
  scene.camera.fovY = radians(60.0f);
  scene.radiosity.maxElementEdge = 1.0;
  scene.radiosity.hemicubeResolution = 64;
  scene.radiosity.tolerance = 1e-6;
  scene.radiosity.maxIterations = 100;
  Result<RenderOutput> out = render(scene, quiet(scene, "radiosity", 1));
  ASSERT_TRUE(out.ok()) << out.error().message;
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  ASSERT_TRUE(embree.ok());
  const CameraFrame frame(scene.camera);
  int spherePixels = 0;
  for (int y = 0; y < scene.camera.height; ++y)
    for (int x = 0; x < scene.camera.width; ++x) {
      const Rgb c = out->image.at(x, y);
      EXPECT_NEAR(c.x, 2.0f, 0.02f) << x << "," << y;
      const Ray ray = frame.generate(x + 0.5f, y + 0.5f);
      RayHit hit;
      if (embree.value()->intersect(ray, hit) && embree.value()->surface(ray, hit).kind == SurfaceKind::Shape)
        ++spherePixels;
    }
  // The sphere fills the middle of the view: 0.8 / 1.9 against tan(30 deg) is about 3/4 of the height.
  EXPECT_GT(spherePixels, 150);
}

TEST(RenderIntegrators, UnknownNamesListTheRadiosityIntegratorsToo) {
  Result<std::unique_ptr<Integrator>> made = radiosityIntegratorFactory()("photon");
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.error().message.find("radiosity, hybrid"), std::string::npos);
  EXPECT_NE(made.error().message.find("whitted"), std::string::npos);
}

}  // namespace
}  // namespace penumbra
