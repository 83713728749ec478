// The path tracer against closed forms: the white furnace L_e / (1 - rho),
// the 1/sqrt(spp) fall of its error, and (with the dielectric code and
// EmbreeScene queries alone) the paraxial focus of a glass ball lens; and
// its direct light against the raycast integrator's, for every light kind.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "raytrace/embree_scene.h"
#include "raytrace/renderer.h"
#include "raytrace/test_scenes.h"
#include "shading/dielectric.h"

namespace penumbra::test {
namespace {

/// The cube [-1, 1]^3 seen from inside: six quads facing inwards, each of
/// reflectance rho and emitted radiance le.
Scene furnace(float rho, float le, int spp, int size) {
  Scene scene;
  Material m;
  m.diffuse = Rgb(rho);
  m.emission = Rgb(le);
  const MaterialId id = scene.addMaterial("furnace", m);
  for (int axis = 0; axis < 3; ++axis)
    for (const float sign : {-1.0f, 1.0f}) {
      Vec3 c(0.0f);
      c[axis] = sign;
      const Vec3 n = -c;  // inwards
      Vec3 u(0.0f);
      u[(axis + 1) % 3] = 1.0f;
      const Vec3 v = glm::cross(n, u);  // u x v = n: counter-clockwise seen from inside
      addPolygon(scene, {c - u - v, c + u - v, c + u + v, c - u + v}, id);
    }
  scene.camera = lookingAt(Vec3(0.1f, 0.2f, 0.3f), Vec3(0.5f, -0.3f, -1.0f), Vec3(0, 1, 0), 100.0f, size, size);
  scene.render.integrator = "path";
  scene.render.spp = spp;
  scene.render.maxDepth = 100000;  // Russian roulette ends the paths
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 0.5f;
  return scene;
}

Image renderOrDie(const Scene& scene) {
  RenderOptions o;
  o.settings = scene.render;
  o.showProgress = false;
  o.threads = 2;
  Result<RenderOutput> out = render(scene, o);
  EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error().message);
  return out.ok() ? out.value().image : Image();
}

struct PixelStats {
  double mean, stdDev, rmse;
};

PixelStats pixelStats(const Image& image, double exact) {
  double sum = 0.0, sum2 = 0.0, err2 = 0.0;
  const int n = image.width * image.height;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double l = image.at(x, y).y;
      sum += l;
      sum2 += l * l;
      err2 += (l - exact) * (l - exact);
    }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean)), std::sqrt(err2 / n)};
}

TEST(Path, WhiteFurnaceConvergesToEmissionOverOneMinusRho) {
  const float le = 1.0f;
  for (const float rho : {0.0f, 0.5f, 0.9f, 0.99f}) {
    // Russian roulette makes the path length geometric: the variance grows with rho.
    const Image image = renderOrDie(furnace(rho, le, rho > 0.95f ? 64 : rho > 0.6f ? 32 : 16, 16));
    const double exact = le / (1.0 - rho);
    const PixelStats s = pixelStats(image, exact);
    if (rho == 0.0f) {
      EXPECT_NEAR(s.mean, exact, 1e-6) << "only the first hit emits";
      EXPECT_NEAR(s.stdDev, 0.0, 1e-6);
      continue;
    }
    // The image mean of 16 x 16 independent pixels: 4 standard errors.
    const double tolerance = 4.0 * s.stdDev / std::sqrt(double(image.width * image.height));
    EXPECT_LT(tolerance, 0.05 * exact) << "rho " << rho << ": the test must be able to fail";
    EXPECT_NEAR(s.mean, exact, tolerance) << "rho " << rho;
  }
}

/// Least-squares slope of log RMSE against log spp in the furnace; exact radiance 2 L_e.
double furnaceErrorSlope(SamplerKind sampler) {
  std::vector<double> xs, ys;
  for (const int spp : {1, 4, 16, 64}) {
    Scene scene = furnace(0.5f, 1.0f, spp, 32);
    scene.render.sampler = sampler;
    const PixelStats s = pixelStats(renderOrDie(scene), 2.0);
    xs.push_back(std::log(double(spp)));
    ys.push_back(std::log(s.rmse));
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) mx += xs[i] / double(xs.size()), my += ys[i] / double(xs.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) sxy += (xs[i] - mx) * (ys[i] - my), sxx += (xs[i] - mx) * (xs[i] - mx);
  return sxy / sxx;
}

TEST(Path, ErrorFallsAsOneOverSquareRootOfSpp) {
  // The PCG streams: Monte Carlo's rate. (The furnace is uniform, so the
  // stratified film positions change nothing.)
  EXPECT_NEAR(furnaceErrorSlope(SamplerKind::Stratified), -0.5, 0.08);
  // The Sobol sampler (the path tracer's default) falls at least as fast.
  EXPECT_LT(furnaceErrorSlope(SamplerKind::Sobol), -0.5 + 0.08);
}

/// A grey floor (y = 0) seen from above at an angle, lit by what `light`
/// adds, with nothing else in view: rendered by `integrator` with direct
/// light only (path: one bounce).
Scene litFloor(const std::string& integrator, const std::function<void(Scene&)>& light) {
  Scene scene;
  addPolygon(scene, {{-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}}, addDiffuse(scene, "floor", Rgb(0.6f)));
  light(scene);
  scene.camera = lookingAt(Vec3(0, 4, 4), Vec3(0, 0, 0), Vec3(0, 1, 0), 50.0f, 24, 24);
  scene.render.integrator = integrator;
  scene.render.spp = integrator == "path" ? 256 : 64;
  scene.render.lightSamples = 16;
  scene.render.maxDepth = integrator == "path" ? 1 : 0;
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 0.5f;
  return scene;
}

/// The mean relative difference of the two images' luminance over the pixels
/// where the reference is lit.
double meanRelativeDifference(const Image& a, const Image& reference) {
  double sum = 0.0, sumReference = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      sum += a.at(x, y).y;
      sumReference += reference.at(x, y).y;
    }
  return std::fabs(sum - sumReference) / sumReference;
}

TEST(Path, DeltaLightsLightAsTheyDoInRaycast) {
  const auto lights = [](Scene& scene) {
    scene.lights.points.push_back({Vec3(0.5f, 2, 0), Rgb(6.0f)});
    scene.lights.spots.push_back({Vec3(-1, 3, 1), glm::normalize(Vec3(0.2f, -1, -0.1f)), Rgb(20.0f),
                                  std::cos(radians(30.0f)), std::cos(radians(20.0f))});
    scene.lights.directionals.push_back({glm::normalize(Vec3(0.3f, -1, 0.2f)), Rgb(0.4f)});
  };
  const Image path = renderOrDie(litFloor("path", lights));
  const Image raycast = renderOrDie(litFloor("raycast", lights));
  ASSERT_GT(pixelStats(raycast, 0.0).mean, 0.05);
  // Delta lights are sampled the same way by both; only the film's pixel
  // positions differ between the two sample counts.
  EXPECT_LT(meanRelativeDifference(path, raycast), 2e-3);
}

TEST(Path, EmissiveShapesAndPolygonsAreSampledWithCorrectMisWeights) {
  // Next-event estimation and BSDF sampling both find these emitters; a
  // wrong light density for either kind would bias path against raycast,
  // which lights by light samples alone.
  const auto lights = [](Scene& scene) {
    addShape(scene, Sphere{Vec3(0.8f, 1.2f, 0.3f), 0.4f}, addEmitter(scene, "ball", Rgb(3.0f)));
    addShape(scene, Sphere{Vec3(0), 1.0f}, addEmitter(scene, "egg", Rgb(1, 4, 2)),
             Transform::translate(Vec3(-1.2f, 1.0f, -0.5f)) * Transform::scale(Vec3(0.3f, 0.7f, 0.45f)));
    addPolygon(scene, {{-0.5f, 2.5f, 1.0f}, {0.5f, 2.5f, 1.0f}, {0.5f, 2.5f, 2.0f}, {-0.5f, 2.5f, 2.0f}},
               addEmitter(scene, "panel", Rgb(5.0f)));
  };
  const Image path = renderOrDie(litFloor("path", lights));
  const Image raycast = renderOrDie(litFloor("raycast", lights));
  ASSERT_GT(pixelStats(raycast, 0.0).mean, 0.05);
  EXPECT_LT(meanRelativeDifference(path, raycast), 0.01);
}

/// Where a ray parallel to the axis at height h crosses the axis after the ball, as z from its centre.
float axisCrossing(const EmbreeScene& embree, float h, float ior) {
  Ray ray{Vec3(0.0f, h, 5.0f), 0.0f, Vec3(0, 0, -1), kInfinity};
  for (int crossing = 0; crossing < 2; ++crossing) {
    RayHit hit;
    if (!embree.intersect(ray, hit)) return kInfinity;
    const SurfaceHit s = embree.surface(ray, hit);
    const Vec3 n = s.frontFace ? s.ns : -s.ns;
    Vec3 t;
    const bool refracted = s.frontFace ? refractDirection(ray.direction, n, 1.0f, ior, t)
                                       : refractDirection(ray.direction, n, ior, 1.0f, t);
    if (!refracted) return kInfinity;
    ray = Ray{offsetRayOrigin(s.p, s.pError, s.ng, t), 0.0f, glm::normalize(t), kInfinity};
  }
  return ray.origin.z - ray.origin.y / ray.direction.y * ray.direction.z;
}

TEST(Path, GlassBallLensFocusesAtItsParaxialFocalDistance) {
  // f = n R / (2 (n - 1)) from the centre: 1.5 R for n = 1.5. Spherical
  // aberration pulls marginal rays closer as h^2; extrapolate to h = 0.
  Scene scene;
  Material glass;
  glass.transmission = Rgb(1.0f);
  glass.ior = 1.5f;
  const float radius = 2.0f, n = 1.5f;
  addShape(scene, Sphere{Vec3(0.0f), radius}, scene.addMaterial("glass", glass));
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  ASSERT_TRUE(built.ok()) << built.error().message;
  const EmbreeScene& embree = *built.value();
  const float expected = n * radius / (2.0f * (n - 1.0f));
  const float h1 = 0.05f * radius, h2 = 0.1f * radius;
  const float f1 = -axisCrossing(embree, h1, n), f2 = -axisCrossing(embree, h2, n);
  EXPECT_LT(f2, f1) << "marginal rays focus closer";
  const float paraxial = f1 - (f2 - f1) / (h2 * h2 - h1 * h1) * h1 * h1;
  EXPECT_NEAR(paraxial, expected, 1e-3f * expected);
  EXPECT_NEAR(-axisCrossing(embree, 0.01f * radius, n), expected, 2e-3f * expected);
}

}  // namespace
}  // namespace penumbra::test
