// The materials section's image textures: the "texture" key, files loaded
// once, tint, scale and wrap, and errors that name the scene file, the place
// in it and the image file.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "engine/scene_loader_test_util.h"

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;

/// A 1 x 1 PNG of one 8-bit colour in a scratch folder; returns its path.
fs::path onePixelPng(const std::string& name, unsigned char r, unsigned char g, unsigned char b) {
  const fs::path dir = fs::temp_directory_path() / ("penumbra-materials-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file.string());
  const unsigned char rgb[3] = {r, g, b};
  EXPECT_TRUE(out && out->open(file.string(), OIIO::ImageSpec(1, 1, 3, OIIO::TypeDesc::UINT8)));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb));
  out->close();
  return file;
}

std::string sceneWithMaterials(const std::string& materials) {
  return "{\"format\": \"penumbra/1\",\n"
         "\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
         "\"materials\": {" + materials + "},\n"
         "\"objects\": [{\"type\": \"sphere\", \"material\": \"a\"}],\n"
         "\"lights\": [{\"type\": \"point\", \"position\": [0, 5, 0], \"intensity\": [1, 1, 1]}]}\n";
}

TEST(SceneLoaderMaterials, TextureIsLoadedOnceAndTinted) {
  const std::string file = onePixelPng("white.png", 255, 255, 255).string();
  const std::string json = sceneWithMaterials(
      "\"a\": {\"texture\": {\"file\": \"" + file + "\", \"scale\": [2, 3], \"wrap\": \"clamp\"}},\n"
      "\"b\": {\"diffuse\": [0.5, 0.25, 0], \"texture\": {\"file\": \"" + file + "\", \"scale\": 4}}");
  Diagnostics d;
  const Result<Scene> r = parse(json, d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Scene& s = r.value();
  ASSERT_EQ(s.textures.size(), 1u) << "one file, one texture, however many materials use it";
  const Material& a = s.materials[0];
  const Material& b = s.materials[1];
  EXPECT_EQ(a.diffuseTexture, 0);
  EXPECT_EQ(b.diffuseTexture, 0);
  EXPECT_EQ(a.textureScale, Vec2(2.0f, 3.0f));
  EXPECT_EQ(b.textureScale, Vec2(4.0f));
  EXPECT_EQ(a.textureWrap, TextureWrap::Clamp);
  EXPECT_EQ(b.textureWrap, TextureWrap::Repeat);
  EXPECT_EQ(a.textureTint, Rgb(1.0f)) << "no diffuse: the texture as it is";
  EXPECT_EQ(b.textureTint, Rgb(0.5f, 0.25f, 0.0f)) << "diffuse tints the texture";
  // A white texture's mean is 1, so `diffuse` (the material's mean) is the tint.
  EXPECT_NEAR(b.diffuse.x, 0.5f, 1e-6f);
  EXPECT_NEAR(b.diffuse.y, 0.25f, 1e-6f);
  EXPECT_TRUE(a.hasDiffuse());
}

TEST(SceneLoaderMaterials, GreyTextureMeanIsTheDecodedGrey) {
  // 8-bit 128 decodes from sRGB to 0.21586.
  const std::string file = onePixelPng("grey.png", 128, 128, 128).string();
  Diagnostics d;
  const Result<Scene> r = parse(sceneWithMaterials("\"a\": {\"texture\": {\"file\": \"" + file + "\"}}"), d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r.value().materials[0].diffuse.y, 0.21586f, 1e-4f);
}

TEST(SceneLoaderMaterials, MissingTextureNamesTheSceneThePlaceAndTheFile) {
  const std::string json = sceneWithMaterials("\"a\": {\"texture\": {\"file\": \"textures/nowhere.png\"}}");
  // Relative to the scene file's folder; the message starts with scene file:line:col of the value.
  expectErrorAt(json, "\"textures/nowhere.png\"",
                {"materials.a.texture.file", "textures/nowhere.png", "no such file", "relative paths"});
}

TEST(SceneLoaderMaterials, UnreadableTextureIsAnError) {
  const std::string json = sceneWithMaterials("\"a\": {\"texture\": {\"file\": \"quad.ply\"}}");
  expectErrorAt(json, "\"quad.ply\"", {"texture quad.ply", "cannot read"});
}

TEST(SceneLoaderMaterials, TextureErrors) {
  const std::string file = onePixelPng("white.png", 255, 255, 255).string();
  expectErrorAt(sceneWithMaterials("\"a\": {\"texture\": {\"file\": \"" + file + "\", \"scale\": 0}}"), "0}}",
                {"scale of 0"});
  expectErrorAt(sceneWithMaterials("\"a\": {\"texture\": {\"file\": \"" + file + "\", \"wrap\": \"mirror\"}}"),
                "\"mirror\"", {"repeat", "clamp"});
  expectErrorAt(sceneWithMaterials("\"a\": {\"texture\": {\"scale\": 1}}"), "{\"scale\"", {"file"});
  expectErrorAt(sceneWithMaterials("\"a\": {\"checker\": {\"colors\": [0, 1], \"scale\": 1}, \"texture\": {\"file\": \"" +
                                   file + "\"}}"),
                "\"texture\"", {"both", "checker"});
}

}  // namespace
}  // namespace penumbra::test
