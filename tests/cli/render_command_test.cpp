// End-to-end: the program renders the shipped Cornell box and the picture
// makes sense; bad input ends with one message and a non-zero exit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "engine/image_io.h"

namespace penumbra::test {
namespace {

/// Mean linear radiance over a rectangle of the image, in fractions of its size.
Rgb regionMean(const Image& img, float x0, float y0, float x1, float y1) {
  Rgb sum(0.0f);
  int n = 0;
  for (int y = int(y0 * img.height); y < int(y1 * img.height); ++y)
    for (int x = int(x0 * img.width); x < int(x1 * img.width); ++x, ++n) sum += img.at(x, y);
  return sum / float(n);
}

TEST(RenderCommand, CornellBoxLooksLikeTheCornellBox) {
  TempDir dir("cornell");
  const auto out = dir / "cornell.exr";
  const auto stats = dir / "stats.json";
  CliResult r = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + out.string() +
                       " --spp 4 --exr-float --stats " + stats.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("wrote"), std::string::npos) << r.output;

  Result<Image> img = readImage(out);
  ASSERT_TRUE(img.ok()) << img.error().message;
  const Image& im = img.value();
  ASSERT_EQ(im.width, 512);
  ASSERT_EQ(im.height, 512);

  // The light sits at the top centre of the picture; nothing is brighter.
  float brightestLum = 0;
  int bx = 0, by = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (luminance(im.at(x, y)) > brightestLum) brightestLum = luminance(im.at(x, y)), bx = x, by = y;
  EXPECT_LT(by, im.height / 6) << "the brightest pixel should be the ceiling light";
  EXPECT_GT(bx, im.width / 3);
  EXPECT_LT(bx, 2 * im.width / 3);

  const Rgb left = regionMean(im, 0.03f, 0.3f, 0.12f, 0.7f);
  const Rgb right = regionMean(im, 0.88f, 0.3f, 0.97f, 0.7f);
  EXPECT_GT(left.x, 2.0f * left.y) << "the left wall should read red";
  EXPECT_GT(left.x, 2.0f * left.z);
  EXPECT_GT(right.y, 1.5f * right.x) << "the right wall should read green";
  EXPECT_GT(right.y, 1.5f * right.z);

  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_GT(j["rays"]["total"].get<double>(), 512.0 * 512.0 * 4.0);
  EXPECT_GT(j["render"]["seconds"].get<double>(), 0.0);
}

TEST(RenderCommand, SameSeedSameImageWithOneAndTwoThreads) {
  TempDir dir("threads");
  const std::string scene = sourcePath("scenes/cornell-box.json");
  ASSERT_EQ(runCli("render " + scene + " -o " + (dir / "a.pfm").string() + " --spp 2 --threads 1 -q").exitCode, 0);
  ASSERT_EQ(runCli("render " + scene + " -o " + (dir / "b.pfm").string() + " --spp 2 --threads 2 -q").exitCode, 0);
  Result<Image> a = readImage(dir / "a.pfm");
  Result<Image> b = readImage(dir / "b.pfm");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->pixels.size(), b->pixels.size());
  for (std::size_t i = 0; i < a->pixels.size(); ++i) ASSERT_EQ(a->pixels[i], b->pixels[i]) << "pixel " << i;
}

TEST(RenderCommand, DeviceCudaRendersOrSaysToUseTheCpu) {
  TempDir dir("cuda");
  const auto out = dir / "cornell.pfm";
  const auto stats = dir / "stats.json";
  CliResult r = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + out.string() +
                       " --spp 1 --device cuda -q --stats " + stats.string());
  if (r.exitCode != 0) {  // no GPU or no CUDA build: one message, and nothing written
    EXPECT_NE(r.output.find("--device cpu"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    return;
  }
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NE(j["device"].get<std::string>(), "cpu");
  EXPECT_EQ(j["rays"]["primary"].get<double>(), 512.0 * 512.0);
  EXPECT_GT(j["gpu"]["kernel_ms"]["trace_primary"].get<double>(), 0.0);
  EXPECT_TRUE(readImage(out).ok());
}

TEST(RenderCommand, DeviceCudaRefusesSamplersItDoesNotDraw) {
  // The GPU draws as the stratified sampler does; another is one message
  // naming the ways out, before any work, even where the GPU stages would run.
  TempDir dir("cuda-sampler");
  const auto out = dir / "cornell.pfm";
  ::setenv("PENUMBRA_GPU_BACKEND", "host", 1);  // the GPU's stages on this CPU: they would render
  CliResult r = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + out.string() +
                       " --integrator raycast --spp 1 --sampler sobol --device cuda -q");
  ::unsetenv("PENUMBRA_GPU_BACKEND");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("--sampler stratified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--device cpu"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  // An unknown sampler lists the known ones.
  CliResult bad = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + out.string() + " --sampler halton");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("sobol"), std::string::npos) << bad.output;
}

TEST(RenderCommand, MissingSceneFileFailsWithItsName) {
  CliResult r = runCli("render /nonexistent/scene.json -o /tmp/x.png");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("/nonexistent/scene.json"), std::string::npos) << r.output;
}

TEST(RenderCommand, MalformedSceneFailsWithLineAndColumnAndWritesNothing) {
  TempDir dir("malformed");
  const auto scene = dir / "broken.json";
  std::ofstream(scene) << "{\n  \"format\": \"penumbra/1\",\n  \"camera\": { \"eye\": [0, 0, 0] \n}\n";
  const auto out = dir / "out.png";
  CliResult r = runCli("render " + scene.string() + " -o " + out.string());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("broken.json:"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "no temporary left behind";
}

TEST(RenderCommand, UnwritableOutputFailsAndLeavesNoPartialFile) {
  TempDir dir("unwritable");
  // A folder that can never be made, even by root: its parent is a file.
  std::ofstream(dir / "blocker") << "a file, not a folder";
  CliResult r = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + (dir / "blocker/x.png").string() +
                       " --spp 1 -q");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("x.png"), std::string::npos) << r.output;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "nothing but the blocker";
}

TEST(RenderCommand, UnknownExtensionIsRefusedBeforeRendering) {
  TempDir dir("ext");
  CliResult r = runCli("render " + sourcePath("scenes/cornell-box.json") + " -o " + (dir / "x.bmpx").string() + " -q");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find(".bmpx"), std::string::npos) << r.output;
}

TEST(InfoCommand, CountsTheCornellBox) {
  CliResult r = runCli("info " + sourcePath("scenes/cornell-box.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("triangles"), std::string::npos);
  EXPECT_NE(r.output.find("white"), std::string::npos);
  EXPECT_NE(r.output.find("red"), std::string::npos);
}

}  // namespace
}  // namespace penumbra::test
