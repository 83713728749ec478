// Image textures: texels read through OpenImageIO (sRGB decoding of 8-bit
// files), bilinear lookups at and between texel centres, both wrap modes,
// and the means the radiosity solver uses; every expected value by hand.
#include "engine/texture.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

namespace penumbra {
namespace {

namespace fs = std::filesystem;

fs::path scratchFolder() {
  const fs::path dir = fs::temp_directory_path() / ("penumbra-texture-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

/// Writes an 8-bit RGB image, row 0 at the top.
void writePng(const fs::path& file, int width, int height, const std::vector<unsigned char>& rgb) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out);
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(file.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb.data()));
  out->close();
}

/// A 2 x 2 grey texture: row 0 (the top, v near 1) holds 0 and 1, row 1 holds 2 and 4.
Texture greyTwoByTwo() {
  Texture t;
  t.name = "grey";
  t.width = 2;
  t.height = 2;
  t.texels = {Rgb(0.0f), Rgb(1.0f), Rgb(2.0f), Rgb(4.0f)};
  t.mean = Rgb(1.75f);
  return t;
}

TEST(Texture, EightBitPngIsDecodedFromSrgb) {
  const fs::path file = scratchFolder() / "four.png";
  // Top row: pure red, then green 128; bottom row: blue 10, then grey 128.
  writePng(file, 2, 2, {255, 0, 0, 0, 128, 0, 0, 0, 10, 128, 128, 128});
  const Result<Texture> t = loadTexture(file, "four.png");
  ASSERT_TRUE(t.ok()) << t.error().message;
  ASSERT_EQ(t->width, 2);
  ASSERT_EQ(t->height, 2);
  // sRGB decode by hand: 128/255 = 0.50196 -> ((0.50196 + 0.055) / 1.055)^2.4 = 0.21586;
  // 10/255 = 0.039216 is on the linear toe: / 12.92 = 0.0030353.
  EXPECT_NEAR(t->texel(0, 0).x, 1.0f, 1e-6f);
  EXPECT_NEAR(t->texel(0, 0).y, 0.0f, 1e-6f);
  EXPECT_NEAR(t->texel(1, 0).y, 0.21586f, 1e-4f);
  EXPECT_NEAR(t->texel(0, 1).z, 0.0030353f, 1e-6f);
  EXPECT_NEAR(t->texel(1, 1).x, 0.21586f, 1e-4f);
  // Mean of the red channel: (1 + 0 + 0 + 0.21586) / 4.
  EXPECT_NEAR(t->mean.x, 0.303965f, 1e-4f);
  // Texel centres in uv: (x + 0.5) / 2 across, 1 - (y + 0.5) / 2 up.
  EXPECT_NEAR(t->lookup(Vec2(0.25f, 0.75f), TextureWrap::Clamp).x, 1.0f, 1e-6f);
  EXPECT_NEAR(t->lookup(Vec2(0.25f, 0.25f), TextureWrap::Clamp).z, 0.0030353f, 1e-6f);
  fs::remove_all(file.parent_path());
}

TEST(Texture, MissingFileIsAnErrorNamingIt) {
  const Result<Texture> t = loadTexture(scratchFolder() / "no-such.png", "textures/no-such.png");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("textures/no-such.png"), std::string::npos) << t.error().message;
  EXPECT_NE(t.error().message.find("no such file"), std::string::npos) << t.error().message;
}

TEST(Texture, UnreadableFileIsAnErrorNamingIt) {
  const fs::path file = scratchFolder() / "garbage.png";
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("this is not a PNG", f);
    std::fclose(f);
  }
  const Result<Texture> t = loadTexture(file, "garbage.png");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("garbage.png"), std::string::npos) << t.error().message;
  fs::remove_all(file.parent_path());
}

TEST(Texture, BilinearAtTexelCentresGivesTheTexels) {
  const Texture t = greyTwoByTwo();
  for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp}) {
    EXPECT_FLOAT_EQ(t.lookup(Vec2(0.25f, 0.75f), wrap).x, 0.0f);
    EXPECT_FLOAT_EQ(t.lookup(Vec2(0.75f, 0.75f), wrap).x, 1.0f);
    EXPECT_FLOAT_EQ(t.lookup(Vec2(0.25f, 0.25f), wrap).x, 2.0f);
    EXPECT_FLOAT_EQ(t.lookup(Vec2(0.75f, 0.25f), wrap).x, 4.0f);
  }
}

TEST(Texture, BilinearBetweenTexelCentres) {
  const Texture t = greyTwoByTwo();
  const TextureWrap w = TextureWrap::Clamp;
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.5f, 0.5f), w).x, 1.75f);   // all four equally
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.5f, 0.75f), w).x, 0.5f);   // halfway along the top row
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.25f, 0.5f), w).x, 1.0f);   // halfway down the left column
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.375f, 0.75f), w).x, 0.25f);  // a quarter of the way from 0 to 1
}

TEST(Texture, EdgesRepeatOrClamp) {
  const Texture t = greyTwoByTwo();
  // At u = 0 the left texel's centre is half a texel away: repeat mixes in
  // the right column (the image's other side), clamp extends the left one.
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.0f, 0.75f), TextureWrap::Repeat).x, 0.5f);
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.0f, 0.75f), TextureWrap::Clamp).x, 0.0f);
  EXPECT_FLOAT_EQ(t.lookup(Vec2(1.0f, 0.25f), TextureWrap::Repeat).x, 3.0f);  // (4 + 2) / 2
  EXPECT_FLOAT_EQ(t.lookup(Vec2(1.0f, 0.25f), TextureWrap::Clamp).x, 4.0f);
  // Outside [0, 1]: repeat comes round again, clamp stays at the edge.
  EXPECT_FLOAT_EQ(t.lookup(Vec2(1.25f, 0.75f), TextureWrap::Repeat).x, 0.0f);
  EXPECT_FLOAT_EQ(t.lookup(Vec2(-0.75f, 0.75f), TextureWrap::Repeat).x, 0.0f);
  EXPECT_FLOAT_EQ(t.lookup(Vec2(1.25f, 0.75f), TextureWrap::Clamp).x, 1.0f);
  EXPECT_FLOAT_EQ(t.lookup(Vec2(0.25f, -3.0f), TextureWrap::Clamp).x, 2.0f);
  // A plane's uv in scene units reaches 1e5: still the texel, not rounding noise.
  EXPECT_NEAR(t.lookup(Vec2(100000.25f, 0.75f), TextureWrap::Repeat).x, 0.0f, 1e-2f);
}

TEST(Texture, MeanOverUvTrianglesIsTheAreaMean) {
  // Two columns, 0 and 1, repeated: across u the bilinear value is 0.5 at
  // u = 0, 0 at 0.25, 1 at 0.75, 0.5 at 1 (piecewise linear). Over the
  // triangle (0,0), (1,0), (0,1), u has density 2(1 - u):
  // int_0^1 2 (1 - u) f(u) du = 0.11458 + 0.20833 + 0.05208 = 0.375.
  Texture t;
  t.width = 2;
  t.height = 1;
  t.texels = {Rgb(0.0f), Rgb(1.0f)};
  t.mean = Rgb(0.5f);
  const Rgb lower = meanOverTriangle(t, TextureWrap::Repeat, Vec2(0, 0), Vec2(1, 0), Vec2(0, 1));
  const Rgb upper = meanOverTriangle(t, TextureWrap::Repeat, Vec2(1, 0), Vec2(1, 1), Vec2(0, 1));
  EXPECT_NEAR(lower.x, 0.375f, 2e-3f);
  EXPECT_NEAR(upper.x, 0.625f, 2e-3f);  // the mirror image: 1 - 0.375
  EXPECT_NEAR(0.5f * (lower.x + upper.x), 0.5f, 1e-4f) << "the two halves make up the whole image";
}

TEST(Texture, MaterialMeanReflectanceIsTintTimesTheTextureMean) {
  std::vector<Texture> textures{greyTwoByTwo()};
  textures[0].texels = {Rgb(0.0f), Rgb(0.2f), Rgb(0.4f), Rgb(0.6f)};
  textures[0].mean = Rgb(0.3f);
  Material m;
  m.diffuseTexture = 0;
  m.textureTint = Rgb(1.0f, 0.5f, 0.0f);
  m.textureScale = Vec2(2.0f);
  EXPECT_NEAR(meanReflectance(m, textures).x, 0.3f, 1e-6f);
  EXPECT_NEAR(meanReflectance(m, textures).y, 0.15f, 1e-6f);
  EXPECT_EQ(meanReflectance(m, textures).z, 0.0f);
  // uv (0.125, 0.375) scaled by 2 is the top-left texel's centre (0.25, 0.75).
  EXPECT_NEAR(m.diffuseAt(Vec3(0.0f), Vec3(0, 1, 0), Vec2(0.125f, 0.375f), textures).y, 0.0f, 1e-6f);
  EXPECT_NEAR(m.diffuseAt(Vec3(0.0f), Vec3(0, 1, 0), Vec2(0.375f, 0.125f), textures).x, 0.6f, 1e-6f);

  Material checker;
  checker.diffuse = Rgb(0.8f);
  checker.checkerColor = Rgb(0.2f);
  checker.checkerScale = 1.0f;
  EXPECT_FLOAT_EQ(meanReflectance(checker, textures).x, 0.5f);
  Material plain;
  plain.diffuse = Rgb(0.7f);
  EXPECT_FLOAT_EQ(meanReflectance(plain, textures, Vec2(0), Vec2(1, 0), Vec2(0, 1)).x, 0.7f);
}

TEST(Texture, PolygonUvRunsFromTheFirstVertex) {
  // A 2 x 4 rectangle from (1, 1): u along the first edge, v along the last one back to v0.
  const std::vector<Vec3> quad{{1, 1, 0}, {3, 1, 0}, {3, 5, 0}, {1, 5, 0}};
  const Vec2 uv = polygonUv(quad, Vec3(2, 4, 0));
  EXPECT_NEAR(uv.x, 0.5f, 1e-6f);
  EXPECT_NEAR(uv.y, 0.75f, 1e-6f);
  EXPECT_NEAR(polygonUv(quad, Vec3(3, 5, 0)).x, 1.0f, 1e-6f);
  EXPECT_NEAR(polygonUv(quad, Vec3(3, 5, 0)).y, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace penumbra
