// Shading records of triangle hits, through the scene loader and Embree:
// smooth (interpolated vertex normals) against flat shading on a low-poly
// sphere, and mesh and polygon uvs carrying an image texture into the
// rendered colour; every expected value by hand.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "engine/scene_loader.h"
#include "raytrace/embree_scene.h"
#include "raytrace/renderer.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("penumbra-surface-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

Scene loadOrDie(const fs::path& file) {
  Diagnostics d;
  Result<Scene> r = loadScene(file, d);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : Scene();
}

// An octahedron: the coarsest sphere mesh, with vertex normals pointing
// radially (the sphere's own normals), so smooth and flat shading differ
// everywhere off the vertices.
const char* kOctahedronObj =
    "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
    "vn 1 0 0\nvn -1 0 0\nvn 0 1 0\nvn 0 -1 0\nvn 0 0 1\nvn 0 0 -1\n"
    "f 1//1 3//3 5//5\nf 3//3 2//2 5//5\nf 2//2 4//4 5//5\nf 4//4 1//1 5//5\n"
    "f 3//3 1//1 6//6\nf 2//2 3//3 6//6\nf 4//4 2//2 6//6\nf 1//1 4//4 6//6\n";

Vec3 shadingNormalAt(const std::string& smoothKey) {
  const fs::path dir = scratch();
  writeText(dir / "octahedron.obj", kOctahedronObj);
  writeText(dir / "sphere.json",
            "{\"format\": \"penumbra/1\", \"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},"
            "\"materials\": {\"white\": {\"diffuse\": 0.5}},"
            "\"objects\": [{\"type\": \"mesh\", \"file\": \"octahedron.obj\", \"material\": \"white\"" +
                smoothKey + "}],"
            "\"lights\": [{\"type\": \"point\", \"position\": [0, 5, 0], \"intensity\": 1}]}");
  const Scene scene = loadOrDie(dir / "sphere.json");
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  EXPECT_TRUE(built.ok());
  if (!built.ok()) return Vec3(0.0f);
  // Aim at the face (1,0,0), (0,1,0), (0,0,1) at barycentrics (0.5, 0.25, 0.25): p = (0.5, 0.25, 0.25).
  const Vec3 p(0.5f, 0.25f, 0.25f);
  const Vec3 origin = p + 2.0f * Vec3(1.0f);
  const Ray ray{origin, 0.0f, p - origin, kInfinity};
  RayHit hit;
  EXPECT_TRUE(built.value()->intersect(ray, hit));
  const SurfaceHit s = built.value()->surface(ray, hit);
  EXPECT_NEAR(s.p.x, 0.5f, 1e-5f);
  EXPECT_NEAR(s.ng.x, 1.0f / std::sqrt(3.0f), 1e-5f);
  return s.ns;
}

TEST(EmbreeSurface, SmoothShadingInterpolatesTheVertexNormals) {
  // 0.5 n1 + 0.25 n3 + 0.25 n5 = (0.5, 0.25, 0.25), of length sqrt(0.375).
  const float len = std::sqrt(0.375f);
  for (const std::string key : {"", ", \"smooth\": true"}) {  // the file has normals: smooth by default
    const Vec3 ns = shadingNormalAt(key);
    EXPECT_NEAR(ns.x, 0.5f / len, 1e-5f) << key;
    EXPECT_NEAR(ns.y, 0.25f / len, 1e-5f) << key;
    EXPECT_NEAR(ns.z, 0.25f / len, 1e-5f) << key;
  }
}

TEST(EmbreeSurface, FlatShadingUsesTheFaceNormal) {
  const Vec3 ns = shadingNormalAt(", \"smooth\": false");
  const float c = 1.0f / std::sqrt(3.0f);
  EXPECT_NEAR(ns.x, c, 1e-6f);
  EXPECT_NEAR(ns.y, c, 1e-6f);
  EXPECT_NEAR(ns.z, c, 1e-6f);
}

/// An 8 x 8 PNG whose four 4 x 4 quadrants are red, green (top row), blue
/// and 8-bit grey 128 (bottom row): bilinear lookups inside a quadrant,
/// more than half a texel from its border, see only its colour.
void writeQuadrantPng(const fs::path& file) {
  const unsigned char colours[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {128, 128, 128}};
  std::vector<unsigned char> rgb;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const unsigned char* c = colours[(y / 4) * 2 + x / 4];
      rgb.insert(rgb.end(), c, c + 3);
    }
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out && out->open(file.string(), OIIO::ImageSpec(8, 8, 3, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb.data()));
  out->close();
}

Image renderTextured(const std::string& object, const std::string& integrator) {
  const fs::path dir = scratch();
  writeQuadrantPng(dir / "quadrants.png");
  // The square [-1, 1]^2 at z = 0, uv (0, 0) at its lower-left corner.
  writeText(dir / "square.obj",
            "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n");
  // Lit head-on by irradiance pi: a Lambertian surface of reflectance rho
  // then has radiance rho / pi * pi = rho.
  writeText(dir / "textured.json",
            "{\"format\": \"penumbra/1\","
            "\"camera\": {\"eye\": [0, 0, 3], \"look_at\": [0, 0, 0], \"fov_y\": 40, \"resolution\": [32, 32]},"
            "\"render\": {\"spp\": 1, \"filter\": {\"type\": \"box\", \"radius\": 0.001}, \"integrator\": \"" +
                integrator + "\"},"
            "\"materials\": {\"tex\": {\"texture\": {\"file\": \"quadrants.png\", \"wrap\": \"clamp\"}}},"
            "\"objects\": [" + object + "],"
            "\"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, -1], \"irradiance\": 3.14159265}]}");
  const Scene scene = loadOrDie(dir / "textured.json");
  RenderOptions options;
  options.settings = scene.render;
  options.showProgress = false;
  Result<RenderOutput> out = render(scene, options);
  EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error().message);
  return out.ok() ? out.value().image : Image();
}

void expectQuadrantColours(const Image& image, const std::string& what) {
  ASSERT_EQ(image.width, 32) << what;
  // Pixel (8, 8)'s centre ray meets z = 0 at x = 3 tan(20 deg) (17/32 - 1) = -0.512,
  // y = +0.512: uv (0.244, 0.756), texel coordinates (1.45, 1.45), inside the red quadrant.
  const float grey = 0.21586f;  // 8-bit 128 decoded from sRGB
  struct Expect {
    int x, y;
    Rgb colour;
  };
  for (const Expect& e : {Expect{8, 8, Rgb(1, 0, 0)}, Expect{24, 8, Rgb(0, 1, 0)}, Expect{8, 24, Rgb(0, 0, 1)},
                          Expect{24, 24, Rgb(grey)}})
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(image.at(e.x, e.y)[k], e.colour[k], 2e-4f) << what << " pixel (" << e.x << ", " << e.y << ")";
}

TEST(EmbreeSurface, ObjUvsCarryTheTextureIntoEveryIntegrator) {
  for (const char* integrator : {"raycast", "whitted"})
    expectQuadrantColours(renderTextured("{\"type\": \"mesh\", \"file\": \"square.obj\", \"material\": \"tex\"}",
                                         integrator),
                          std::string("OBJ square, ") + integrator);
}

TEST(EmbreeSurface, QuadUvsRunFromItsFirstVertex) {
  // A quad's uv: (0, 0) at vertex 0, u along its first edge, v along its last.
  expectQuadrantColours(
      renderTextured("{\"type\": \"quad\", \"vertices\": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], "
                     "\"material\": \"tex\"}",
                     "raycast"),
      "quad");
}

}  // namespace
}  // namespace penumbra
