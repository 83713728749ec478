// The Whitted integrator through the whole renderer, against radiances worked
// by hand: Fresnel and Beer-Lambert through slabs, nested media, pruning
// counts, mirror images, the checkerboard, adaptive sampling, and the absence
// of self-intersection artifacts at scene scales 1e-3 and 1e5.
#include <gtest/gtest.h>

#include "raytrace/renderer.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

/// One sample at every pixel's centre, Whitted's integrator.
void pinhole(Scene& scene, int maxDepth) {
  scene.render.integrator = "whitted";
  scene.render.spp = 1;
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 1e-3f;
  scene.render.maxDepth = maxDepth;
  scene.render.minWeight = 0.0f;
}

RenderOutput renderOrDie(const Scene& scene) {
  RenderOptions o;
  o.settings = scene.render;
  o.showProgress = false;
  o.threads = 2;
  Result<RenderOutput> out = render(scene, o);
  EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error().message);
  return out.ok() ? std::move(out.value()) : RenderOutput{};
}

MaterialId addGlass(Scene& scene, const std::string& name, float ior, Rgb absorption = Rgb(0.0f)) {
  Material m;
  m.transmission = Rgb(1.0f);
  m.ior = ior;
  m.absorption = absorption;
  return scene.addMaterial(name, m);
}

/// A big emitter facing +z at z = zBackdrop: what the camera looks at through things.
void addBackdrop(Scene& scene, float z, float halfSize, Rgb le) {
  addPolygon(scene, {{-halfSize, -halfSize, z}, {halfSize, -halfSize, z}, {halfSize, halfSize, z}, {-halfSize, halfSize, z}},
             addEmitter(scene, "backdrop", le));
}

float fresnel0(float n1, float n2) { return ((n1 - n2) / (n1 + n2)) * ((n1 - n2) / (n1 + n2)); }

TEST(Whitted, AbsorbingSlabAtNormalIncidenceFollowsFresnelAndBeerLambert) {
  // Two crossings at normal incidence, (1 - R0)^2, and exp(-sigma d) inside;
  // max depth 2 ends the tree right after the backdrop, so no inter-reflections.
  Scene scene;
  const float sigma = 0.7f, thickness = 0.5f;
  addShape(scene, Box{Vec3(-5, -5, -1.0f - thickness), Vec3(5, 5, -1.0f)}, addGlass(scene, "glass", 1.5f, Rgb(sigma, 0, 2 * sigma)));
  addBackdrop(scene, -4.0f, 50.0f, Rgb(1.0f));
  scene.camera = lookingAt(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 1.0f, 5, 5);
  pinhole(scene, 2);
  const Image image = renderOrDie(scene).image;
  const float t = (1.0f - fresnel0(1.0f, 1.5f)) * (1.0f - fresnel0(1.0f, 1.5f));
  EXPECT_NEAR(image.at(2, 2).x, t * std::exp(-sigma * thickness), 1e-4f);
  EXPECT_NEAR(image.at(2, 2).y, t, 1e-4f);
  EXPECT_NEAR(image.at(2, 2).z, t * std::exp(-2 * sigma * thickness), 1e-4f);
}

TEST(Whitted, GlassInWaterCrossesWaterGlassBoundaries) {
  // Air | water | glass | water | air at normal incidence: the glass faces
  // see the indices 1.33 and 1.5, not 1 and 1.5.
  Scene scene;
  addShape(scene, Box{Vec3(-5, -5, -3), Vec3(5, 5, -1)}, addGlass(scene, "water", 1.33f));
  addShape(scene, Box{Vec3(-4, -4, -2.5f), Vec3(4, 4, -1.5f)}, addGlass(scene, "glass", 1.5f));
  addBackdrop(scene, -4.0f, 50.0f, Rgb(1.0f));
  scene.camera = lookingAt(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 1.0f, 5, 5);
  pinhole(scene, 4);
  const Image image = renderOrDie(scene).image;
  const float airWater = 1.0f - fresnel0(1.0f, 1.33f), waterGlass = 1.0f - fresnel0(1.33f, 1.5f);
  const float expected = airWater * airWater * waterGlass * waterGlass;
  EXPECT_NEAR(image.at(2, 2).x, expected, 1e-4f);
  const float airGlass = 1.0f - fresnel0(1.0f, 1.5f);
  EXPECT_GT(std::abs(image.at(2, 2).x - airWater * airWater * airGlass * airGlass), 1e-2f) << "not glass against air";
}

TEST(Whitted, MaxDepthAndMinWeightCutTheTreeBetweenParallelMirrors) {
  // Two facing mirrors: every camera ray bounces back and forth forever, so
  // the tree is a chain that only the two rules end.
  for (const bool byWeight : {false, true}) {
    Scene scene;
    Material mirror;
    mirror.mirror = Rgb(byWeight ? 0.5f : 1.0f);
    const MaterialId id = scene.addMaterial("mirror", mirror);
    addPolygon(scene, {{-50, -50, -1}, {50, -50, -1}, {50, 50, -1}, {-50, 50, -1}}, id);  // faces +z
    addPolygon(scene, {{-50, -50, 1}, {-50, 50, 1}, {50, 50, 1}, {50, -50, 1}}, id);      // faces -z
    scene.camera = lookingAt(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 10.0f, 4, 4);
    pinhole(scene, byWeight ? 20 : 3);
    scene.render.minWeight = byWeight ? 0.2f : 0.0f;
    const Stats stats = renderOrDie(scene).stats;
    // By depth: primary + 3 reflections. By weight: 1, 0.5, 0.25 traced; 0.125 cut.
    const double nodes = byWeight ? 3.0 : 4.0;
    EXPECT_DOUBLE_EQ(stats.number("ray_tree.nodes_per_pixel_mean"), nodes) << byWeight;
    EXPECT_DOUBLE_EQ(stats.number("ray_tree.nodes_per_pixel_max"), nodes) << byWeight;
    EXPECT_DOUBLE_EQ(stats.number(byWeight ? "ray_tree.cut_by_weight" : "ray_tree.cut_by_depth"), 16.0);
    EXPECT_DOUBLE_EQ(stats.number(byWeight ? "ray_tree.cut_by_depth" : "ray_tree.cut_by_weight"), 0.0);
    EXPECT_DOUBLE_EQ(stats.number("rays.secondary"), 16.0 * (nodes - 1.0));
  }
}

TEST(Whitted, MirrorFloorShowsTheMirroredEmitter) {
  // An emitter above a mirror floor looks, from the camera, exactly like its
  // copy reflected through the floor plane (times the reflectance) with no floor.
  auto scene = [](bool mirrored) {
    Scene s;
    const Rgb le(2.0f);
    const float k = 0.8f;
    if (!mirrored) {
      Material mirror;
      mirror.mirror = Rgb(k);
      addPolygon(s, {{-20, 0, -20}, {-20, 0, 20}, {20, 0, 20}, {20, 0, -20}}, s.addMaterial("mirror", mirror));
      addPolygon(s, {{-1, 0.5f, -6}, {1.5f, 0.5f, -6}, {1.5f, 2.0f, -6}, {-1, 2.0f, -6}}, addEmitter(s, "lamp", le));
    } else {
      // y -> -y reverses the winding; listing the corners the other way keeps it facing +z.
      addPolygon(s, {{-1, -0.5f, -6}, {-1, -2.0f, -6}, {1.5f, -2.0f, -6}, {1.5f, -0.5f, -6}}, addEmitter(s, "lamp", k * le));
      addPolygon(s, {{-1, 0.5f, -6}, {1.5f, 0.5f, -6}, {1.5f, 2.0f, -6}, {-1, 2.0f, -6}}, addEmitter(s, "lamp2", le));
    }
    s.camera = lookingAt(Vec3(0, 0.3f, 0), Vec3(0, 0.3f, -1), Vec3(0, 1, 0), 60.0f, 32, 32);
    pinhole(s, 2);
    return s;
  };
  const Image withMirror = renderOrDie(scene(false)).image;
  const Image withCopy = renderOrDie(scene(true)).image;
  int lit = 0, differ = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      lit += withCopy.at(x, y).x > 1.0f && withCopy.at(x, y).x < 1.7f ? 1 : 0;  // the reflection
      differ += std::abs(withMirror.at(x, y).x - withCopy.at(x, y).x) > 1e-5f ? 1 : 0;
    }
  EXPECT_GT(lit, 20) << "the reflection is in view";
  EXPECT_LE(differ, 2) << "only pixels whose centres graze an edge may differ";
}

/// A tilted diffuse plane lit by a directional light, scaled by `scale` and moved far from the origin.
TEST(Whitted, LitPlaneIsUniformAtExtremeScales) {
  for (const float scale : {1e-3f, 1e5f}) {
    Scene scene;
    const Vec3 centre = Vec3(3.7f, -1.3f, 2.1f) * scale;
    const Vec3 n = glm::normalize(Vec3(0.3f, 1.0f, 0.2f));
    const Vec3 u = glm::normalize(glm::cross(n, Vec3(0, 0, 1))), v = glm::cross(n, u);
    const float h = 10.0f * scale;
    addPolygon(scene, {centre - h * u - h * v, centre - h * u + h * v, centre + h * u + h * v, centre + h * u - h * v},
               addDiffuse(scene, "floor", Rgb(0.5f)));
    const Vec3 toLight = glm::normalize(Vec3(-0.2f, 1.0f, 0.4f));
    scene.lights.directionals.push_back({-toLight, Rgb(3.0f)});
    scene.camera = lookingAt(centre + 3.0f * scale * n + 0.5f * scale * u, centre, v, 60.0f, 24, 24);
    pinhole(scene, 2);
    const Image image = renderOrDie(scene).image;
    const float expected = 0.5f / kPi * 3.0f * glm::dot(n, toLight);
    int off = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) off += std::abs(image.at(x, y).x - expected) > 1e-4f * expected ? 1 : 0;
    EXPECT_EQ(off, 0) << "scale " << scale << ": shadow acne";
  }
}

TEST(Whitted, GlassSphereHasNoRefractionSpecklesAtExtremeScales) {
  for (const float scale : {1e-3f, 1e5f}) {
    Scene scene;
    const Vec3 offset = Vec3(1.3f, -2.9f, 0.7f) * scale;
    addShape(scene, Sphere{offset, scale}, addGlass(scene, "glass", 1.5f));
    addPolygon(scene, {offset + scale * Vec3(-100, -100, -4), offset + scale * Vec3(100, -100, -4),
                       offset + scale * Vec3(100, 100, -4), offset + scale * Vec3(-100, 100, -4)},
               addEmitter(scene, "backdrop", Rgb(1.0f)));
    scene.camera = lookingAt(offset + Vec3(0, 0, 6.0f * scale), offset, Vec3(0, 1, 0), 20.0f, 32, 32);
    pinhole(scene, 6);
    const Image image = renderOrDie(scene).image;
    // The sphere spans about 19 of the 32 pixels; within half its radius the
    // incidence stays under 30 degrees: two crossings transmit 0.91 to 0.93.
    int bad = 0, inside = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        const float r = std::hypot(float(x) + 0.5f - 16.0f, float(y) + 0.5f - 16.0f);
        if (r > 4.5f) continue;
        ++inside;
        const float l = image.at(x, y).x;
        bad += (l < 0.9f || l > 0.95f) ? 1 : 0;
      }
    EXPECT_GT(inside, 40);
    EXPECT_EQ(bad, 0) << "scale " << scale << ": refraction speckle";
  }
}

TEST(Whitted, CheckerboardAlternatesItsTwoColours) {
  Material m;
  m.diffuse = Rgb(0.8f);
  m.checkerColor = Rgb(0.1f);
  m.checkerScale = 2.0f;
  const Vec3 up(0, 1, 0);
  EXPECT_EQ(m.diffuseAt(Vec3(0.5f, 0.0f, 0.5f), up), Rgb(0.8f));
  EXPECT_EQ(m.diffuseAt(Vec3(2.5f, 0.0f, 0.5f), up), Rgb(0.1f));
  EXPECT_EQ(m.diffuseAt(Vec3(2.5f, 0.0f, 2.5f), up), Rgb(0.8f));
  EXPECT_EQ(m.diffuseAt(Vec3(-0.5f, 0.0f, 0.5f), up), Rgb(0.1f)) << "squares continue across zero";
  EXPECT_EQ(m.diffuseAt(Vec3(0.5f, -1e-7f, 0.5f), up), m.diffuseAt(Vec3(0.5f, 1e-7f, 0.5f), up))
      << "the plane's own axis does not count";

  Scene scene;
  addPolygon(scene, {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}, scene.addMaterial("checker", m));
  scene.lights.directionals.push_back({Vec3(0, -1, 0), Rgb(kPi)});
  scene.camera = lookingAt(Vec3(0, 4, 0), Vec3(0), Vec3(0, 0, -1), 90.0f, 8, 8);  // pixel = 1 unit
  pinhole(scene, 0);
  const Image image = renderOrDie(scene).image;
  // Pixel (x, y) sees world (x - 3.5, z = y - 3.5): the square of (0.5, 0.5) is light, its neighbour dark.
  EXPECT_NEAR(image.at(4, 4).x, 0.8f, 1e-5f);
  EXPECT_NEAR(image.at(5, 4).x, 0.8f, 1e-5f);
  EXPECT_NEAR(image.at(6, 4).x, 0.1f, 1e-5f);
  EXPECT_NEAR(image.at(3, 4).x, 0.1f, 1e-5f);
}

TEST(Whitted, AdaptiveSamplingRefinesOnlyEdgesAndIsDeterministic) {
  Scene scene;
  addPolygon(scene, {{-0.3608f, -5, -2}, {5, -5, -2}, {5, 5, -2}, {-0.3608f, 5, -2}}, addEmitter(scene, "lamp", Rgb(1.0f)));
  scene.camera = lookingAt(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 60.0f, 16, 16);
  scene.render.integrator = "whitted";
  scene.render.spp = 4;
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 0.5f;
  scene.render.adaptiveThreshold = 0.1f;
  const RenderOutput a = renderOrDie(scene);
  const RenderOutput b = renderOrDie(scene);
  // The edge runs down the middle of column 5 (x = (5.5 / 8 - 1) 2 tan(30 deg)), so the 2 x 2
  // strata always see both sides there and nowhere else.
  EXPECT_EQ(a.stats.number("render.adaptive_pixels"), 16.0);
  EXPECT_EQ(a.stats.number("rays.primary"), 16.0 * 16.0 * 4.0 + 16.0 * 4.0 * 3.0);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_EQ(a.image.at(x, y), b.image.at(x, y));
  EXPECT_EQ(a.image.at(15, 8), Rgb(1.0f));
  EXPECT_EQ(a.image.at(0, 8), Rgb(0.0f));
}

TEST(Whitted, TransparentShadowsAreAttenuatedNotBlocked) {
  // A clear glass pane between a point light and a floor: the floor behind
  // it gets (1 - R0)^2 of the light (the pane is taken at normal incidence: the light is straight above).
  Scene scene;
  addPolygon(scene, {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}, addDiffuse(scene, "floor", Rgb(0.5f)));
  addShape(scene, Box{Vec3(-0.5f, 1.0f, -0.5f), Vec3(0.5f, 1.2f, 0.5f)}, addGlass(scene, "glass", 1.5f));
  scene.lights.points.push_back({Vec3(0, 3, 0), Rgb(9.0f)});
  scene.camera = lookingAt(Vec3(2, 0.5f, 0), Vec3(0, 0, 0), Vec3(0, 1, 0), 5.0f, 9, 9);
  pinhole(scene, 0);
  const Image image = renderOrDie(scene).image;
  const float t = (1.0f - fresnel0(1.0f, 1.5f)) * (1.0f - fresnel0(1.0f, 1.5f));
  EXPECT_NEAR(image.at(4, 4).x, t * 0.5f / kPi * 9.0f / 9.0f, 2e-3f * 0.5f / kPi);
}

}  // namespace
}  // namespace penumbra::test
