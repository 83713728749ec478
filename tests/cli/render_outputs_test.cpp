// End-to-end: the layers and metadata `penumbra render` writes beside the
// image, on a scene whose answers are known: a wall facing the camera at a
// known distance, with known reflectance, smaller than the view.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli/cli_runner.h"
#include "cli/image_file.h"
#include "engine/image_io.h"

namespace penumbra::test {
namespace {

// The wall spans [-1, 1]^2 in the plane z = 0 and faces +z; the eye is at z = 5.
// With a 40 degree field the view spans +-1.82 there, so the corners see nothing.
constexpr const char* kWallScene = R"({
  "format": "penumbra/1",
  "camera": { "eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [32, 32] },
  "render": { "integrator": "raycast", "spp": 4, "seed": 3 },
  "materials": { "wall": { "diffuse": [0.5, 0.25, 0.125] } },
  "objects": [ { "type": "quad", "material": "wall", "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]] } ],
  "lights": [ { "type": "point", "position": [0.3, 0.2, 3], "intensity": [10, 10, 10] } ]
})";

std::filesystem::path writeWallScene(const TempDir& dir) {
  const auto file = dir / "wall.json";
  std::ofstream(file) << kWallScene;
  return file;
}

/// The layers of `device` ("cpu", or "cuda" on the GPU renderer's host backend).
void expectKnownAovLayers(const std::string& device) {
  TempDir dir("aov-exr-" + device);
  const auto out = dir / "wall.exr";
  ::setenv("PENUMBRA_GPU_BACKEND", "host", 1);
  CliResult r = runCli("render " + writeWallScene(dir).string() + " -o " + out.string() +
                       " --exr-float -q --aov albedo,normal,depth,variance,alpha --device " + device);
  ::unsetenv("PENUMBRA_GPU_BACKEND");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const ImageFile f = readImageFile(out);
  ASSERT_EQ(f.width, 32) << "unreadable " << out;
  for (const char* c : {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z", "Z",
                        "variance.R", "variance.G", "variance.B"})
    EXPECT_GE(f.channel(c), 0) << "missing channel " << c;
  if (::testing::Test::HasFailure()) return;

  // The centre sees only the wall: every sample hits it.
  const int cx = 16, cy = 16;
  EXPECT_FLOAT_EQ(f.at(cx, cy, f.channel("A")), 1.0f);
  EXPECT_NEAR(f.at(cx, cy, f.channel("albedo.R")), 0.5f, 1e-6f);
  EXPECT_NEAR(f.at(cx, cy, f.channel("albedo.G")), 0.25f, 1e-6f);
  EXPECT_NEAR(f.at(cx, cy, f.channel("albedo.B")), 0.125f, 1e-6f);
  EXPECT_NEAR(f.at(cx, cy, f.channel("N.X")), 0.0f, 1e-6f);
  EXPECT_NEAR(f.at(cx, cy, f.channel("N.Y")), 0.0f, 1e-6f);
  EXPECT_NEAR(f.at(cx, cy, f.channel("N.Z")), 1.0f, 1e-6f);
  // Camera-space depth of a plane facing the camera is the same at every pixel that sees it.
  for (int y = 10; y < 22; ++y)
    for (int x = 10; x < 22; ++x) EXPECT_NEAR(f.at(x, y, f.channel("Z")), 5.0f, 1e-4f) << x << "," << y;
  // A corner sees nothing.
  EXPECT_FLOAT_EQ(f.at(0, 0, f.channel("A")), 0.0f);
  EXPECT_TRUE(std::isinf(f.at(0, 0, f.channel("Z"))));
  EXPECT_FLOAT_EQ(f.at(0, 0, f.channel("N.Z")), 0.0f);
  // An edge pixel of the wall is partly covered; its samples disagree, so its variance is the larger.
  int edgeX = -1;
  for (int x = 0; x < 32 && edgeX < 0; ++x) {
    const float a = f.at(x, cy, f.channel("A"));
    if (a > 0.0f && a < 1.0f) edgeX = x;
  }
  ASSERT_GE(edgeX, 0) << "no partly covered pixel along the middle row";
  EXPECT_GT(f.at(edgeX, cy, f.channel("variance.R")), 10.0f * f.at(cx, cy, f.channel("variance.R")));
  EXPECT_GE(f.at(cx, cy, f.channel("variance.R")), 0.0f);
}

TEST(RenderOutputs, ExrHoldsEveryAovLayerWithTheKnownValues) { expectKnownAovLayers("cpu"); }
TEST(RenderOutputs, DeviceCudaExrHoldsEveryAovLayerWithTheKnownValues) { expectKnownAovLayers("cuda"); }

TEST(RenderOutputs, AovsAreFilesBesideAPngAndItsAlphaIsItsOwn) {
  TempDir dir("aov-png");
  const auto out = dir / "wall.png";
  CliResult r = runCli("render " + writeWallScene(dir).string() + " -o " + out.string() +
                       " -q --aov alpha,albedo,depth");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const ImageFile png = readImageFile(out);
  ASSERT_EQ(png.channels.size(), 4u) << "RGBA";
  EXPECT_FLOAT_EQ(png.at(16, 16, 3), 1.0f);
  EXPECT_FLOAT_EQ(png.at(0, 0, 3), 0.0f);
  EXPECT_TRUE(std::filesystem::exists(dir / "wall.albedo.png"));
  // Depth is data, not colour: floats beside an 8-bit image.
  Result<Image> depth = readImage(dir / "wall.depth.pfm");
  ASSERT_TRUE(depth.ok()) << depth.error().message;
  EXPECT_NEAR(depth->at(16, 16).x, 5.0f, 1e-4f);
  EXPECT_FALSE(std::filesystem::exists(dir / "wall.alpha.pfm")) << "a PNG holds its alpha itself";
}

TEST(RenderOutputs, AovsLeaveTheImageAsItWas) {
  TempDir dir("aov-same");
  const std::string scene = writeWallScene(dir).string();
  ASSERT_EQ(runCli("render " + scene + " -o " + (dir / "a.pfm").string() + " -q").exitCode, 0);
  ASSERT_EQ(runCli("render " + scene + " -o " + (dir / "b.pfm").string() + " -q --aov albedo,variance").exitCode, 0);
  Result<Image> a = readImage(dir / "a.pfm"), b = readImage(dir / "b.pfm");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->pixels, b->pixels);
}

TEST(RenderOutputs, ExrMetadataHoldsEverySettingThatShapedTheImage) {
  TempDir dir("metadata");
  const auto out = dir / "cornell.exr";
  CliResult r = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + out.string() +
                       " -q --integrator whitted --spp 2 --max-depth 3 --light-samples 2 --seed 7 --resolution 24x24");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(attribute(out, "penumbra:integrator"), "whitted");
  EXPECT_EQ(attribute(out, "penumbra:max_depth"), "3");
  EXPECT_EQ(attribute(out, "penumbra:light_samples"), "2");
  EXPECT_EQ(attribute(out, "penumbra:seed"), "7");
  EXPECT_EQ(attribute(out, "penumbra:filter"), "gaussian 1.5");
  EXPECT_EQ(attribute(out, "penumbra:fov_y_degrees"), "39.3");
  EXPECT_NE(attribute(out, "penumbra:command_line").find("--max-depth 3"), std::string::npos);
  EXPECT_EQ(attribute(out, "penumbra:scene_hash").rfind("fnv1a64:", 0), 0u);
  EXPECT_EQ(attribute(out, "penumbra:partial"), "");

  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(out.string());
  ASSERT_TRUE(in);
  const OIIO::ParamValue* toCamera = in->spec().find_attribute("worldToCamera", OIIO::TypeMatrix44);
  ASSERT_NE(toCamera, nullptr);
  // The eye (278, 273, -800) goes to the camera's origin; row vectors times the matrix, as OpenEXR has it.
  const float* m = static_cast<const float*>(toCamera->data());
  const float eye[3] = {278.0f, 273.0f, -800.0f};
  for (int column = 0; column < 3; ++column) {
    float v = m[12 + column];
    for (int row = 0; row < 3; ++row) v += eye[row] * m[4 * row + column];
    EXPECT_NEAR(v, 0.0f, 1e-3f) << "column " << column;
  }
}

}  // namespace
}  // namespace penumbra::test
