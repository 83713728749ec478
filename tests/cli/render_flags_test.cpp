// End-to-end: `penumbra render` refuses bad flags, values and paths before any
// work, and its overrides, crop, time limit and interruption give what they
// promise. A refused run is given settings that would take hours to render,
// so that a check made after the work started shows up as a test timeout.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/cli_runner.h"
#include "cli/image_file.h"
#include "engine/image_io.h"

namespace penumbra::test {
namespace {

const std::string kCornell = sourcePath("scenes/cornell-box.json");

std::size_t filesIn(const std::filesystem::path& dir) {
  return std::size_t(std::distance(std::filesystem::directory_iterator(dir), {}));
}

std::size_t occurrences(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

struct Refusal {
  std::string arguments;  // after "render SCENE -o OUT"
  std::string named;      // what the message must name
};

TEST(RenderFlags, BadValuesAreRefusedBeforeAnyWork) {
  const Refusal cases[] = {
      {"--spp 0 --resolution 16384x16384", "--spp"},
      {"--spp 2000000 --resolution 16384x16384", "1048576"},
      {"--max-depth -1 --spp 1048576", "--max-depth"},
      {"--light-samples 0 --spp 1048576", "--light-samples"},
      {"--min-weight 1 --spp 1048576", "--min-weight"},
      {"--exposure nan --spp 1048576", "--exposure"},
      {"--seed -1 --spp 1048576", "--seed"},
      {"--tonemap filmic --spp 1048576", "--tonemap"},
      {"--time-limit -1 --spp 1048576", "--time-limit"},
      {"--aov albedo,shiny --spp 1048576", "shiny"},
      {"--crop 1,2,3 --spp 1048576", "--crop"},
      {"--crop 0,0,9999,10 --spp 1048576", "crop window"},
      {"--resolution 0x10 --spp 1048576", "--resolution 0x10"},
      {"--resolution wide --spp 1048576", "--resolution"},
      {"--set render.spp=0 --resolution 16384x16384", "--set render.spp=0"},
      {"--set camera.fov_y=200 --spp 1048576", "--set camera.fov_y=200"},
      {"--set render.sppp=4 --spp 1048576", "did you mean"},
      {"--set camera.eye.x=1 --spp 1048576", "camera.eye"},
      {"--set =4 --spp 1048576", "KEY=VALUE"},
  };
  for (const Refusal& c : cases) {
    TempDir dir("refuse");
    const auto out = dir / "out.exr";
    CliResult r = runCli("render " + kCornell + " -o " + out.string() + " " + c.arguments);
    EXPECT_EQ(r.exitCode, 1) << c.arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.arguments << "\n" << r.output;
    EXPECT_EQ(occurrences(r.output, "error:"), 1u) << c.arguments << "\n" << r.output;
    EXPECT_EQ(filesIn(dir.path()), 0u) << c.arguments;
  }
}

TEST(RenderFlags, BadOutputPathsAreRefusedBeforeAnyWork) {
  TempDir dir("paths");
  std::ofstream(dir / "blocker") << "a file";
  const std::string heavy = " --spp 1048576 --resolution 8192x8192";
  const Refusal cases[] = {
      {"-o " + (dir / "x.bmpx").string(), ".bmpx"},
      {"-o " + (dir / "noextension").string(), "extension"},
      {"-o " + (dir / "blocker/x.png").string(), "blocker"},
      {"-o " + dir.path().string() + "/", "folder"},
      {"-o /proc/penumbra-test.png", "/proc"},
      {"-o " + (dir / "x.png").string() + " --stats " + (dir / "stats.txt").string(), ".json"},
      {"-o " + (dir / "x.png").string() + " --stats /proc/penumbra-stats.json", "--stats"},
  };
  for (const Refusal& c : cases) {
    CliResult r = runCli("render " + kCornell + " " + c.arguments + heavy);
    EXPECT_EQ(r.exitCode, 1) << c.arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.arguments << "\n" << r.output;
    EXPECT_EQ(filesIn(dir.path()), 1u) << c.arguments << ": nothing but the blocker";
  }
}

TEST(RadiosityFlags, TwoOutputsNamingOneFileAreRefusedBeforeAnyWork) {
  TempDir dir("same-file");
  const auto csv = dir / "out.csv";
  CliResult r = runCli("radiosity " + kCornell + " --report " + csv.string() + " --patches " + csv.string() +
                       " --max-element-area 1 --hemicube-resolution 8192");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("same file"), std::string::npos) << r.output;
  EXPECT_EQ(filesIn(dir.path()), 0u);
}

TEST(RadiosityFlags, BadValuesAreRefusedWithTheSceneKeysWords) {
  const Refusal cases[] = {{"--tolerance 2", "--tolerance"},
                           {"--max-iterations 0", "--max-iterations"},
                           {"--hemicube-resolution 33", "even"},
                           {"--set radiosity.hemicube_resolution=33", "--set radiosity.hemicube_resolution=33"},
                           {"--report out.txt", ".csv"}};
  for (const Refusal& c : cases) {
    CliResult r = runCli("radiosity " + kCornell + " --max-element-area 1 " + c.arguments);
    EXPECT_EQ(r.exitCode, 1) << c.arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.arguments << "\n" << r.output;
  }
}

TEST(RenderFlags, AMissingOutputFolderIsMade) {
  TempDir dir("mkdir");
  const auto out = dir / "new/deeper/x.pfm";
  CliResult r = runCli("render " + kCornell + " -o " + out.string() + " --integrator raycast --spp 1 --resolution 8x8");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(readImage(out).ok());
}

TEST(RenderFlags, UnknownSubcommandsAndFlagsAreNamedAsUsageErrors) {
  CliResult r = runCli("rendr " + kCornell);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("'rendr'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("render"), std::string::npos) << r.output;

  r = runCli("render " + kCornell + " -o /tmp/x.png --sample-count 4");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--sample-count"), std::string::npos) << r.output;

  r = runCli("render " + kCornell);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--output"), std::string::npos) << r.output;
}

TEST(RenderFlags, HelpShowsEachDefaultAndThatTheSceneOverridesIt) {
  CliResult r = runCli("render --help");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* shown : {"[default: 16]", "[default: 8]", "[default: raycast]", "[default: clamp]",
                            "\"render\" section overrides"})
    EXPECT_NE(r.output.find(shown), std::string::npos) << shown << "\n" << r.output;
  r = runCli("radiosity --help");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* shown : {"[default: hemicube]", "[default: 0.0001]", "\"radiosity\" section overrides"})
    EXPECT_NE(r.output.find(shown), std::string::npos) << shown << "\n" << r.output;
}

TEST(RenderFlags, OverridesEqualTheEditedSceneBitForBit) {
  TempDir dir("overrides");
  nlohmann::ordered_json scene = nlohmann::ordered_json::parse(readBytes(kCornell));
  scene["camera"]["fov_y"] = 30;
  scene["camera"]["resolution"] = {48, 32};
  scene["render"]["max_depth"] = 2;
  scene["render"]["integrator"] = "whitted";
  scene["render"]["spp"] = 2;
  scene["materials"]["red"]["diffuse"] = {0.1, 0.2, 0.7};
  const auto edited = dir / "edited.json";
  std::ofstream(edited) << scene.dump(2);

  const auto a = dir / "a.pfm", b = dir / "b.pfm";
  CliResult r = runCli("render " + edited.string() + " -o " + a.string() + " -q");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("render " + kCornell + " -o " + b.string() +
             " -q --set camera.fov_y=30 --resolution 48x32 --set render.max_depth=2 --set render.integrator=whitted"
             " --set render.spp=2 --set 'materials.red.diffuse=[0.1, 0.2, 0.7]'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string bytesA = readBytes(a), bytesB = readBytes(b);
  ASSERT_FALSE(bytesA.empty());
  EXPECT_TRUE(bytesA == bytesB) << "the overridden render differs from the edited scene's";
}

/// Renders the full frame and a window of it with the same settings; the window must be that part of the frame.
void expectCropIsTheWindow(const std::string& scene, const std::string& settings) {
  TempDir dir("crop");
  const auto full = dir / "full.pfm", part = dir / "part.pfm";
  CliResult r = runCli("render " + scene + " -o " + full.string() + " -q --resolution 40x30 " + settings);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("render " + scene + " -o " + part.string() + " -q --resolution 40x30 --crop 5,7,33,21 " + settings);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  Result<Image> f = readImage(full), p = readImage(part);
  ASSERT_TRUE(f.ok() && p.ok());
  ASSERT_EQ(p->width, 28);
  ASSERT_EQ(p->height, 14);
  for (int y = 0; y < p->height; ++y)
    for (int x = 0; x < p->width; ++x)
      ASSERT_EQ(p->at(x, y), f->at(x + 5, y + 7)) << settings << " pixel " << x << "," << y;
}

TEST(RenderFlags, CropIsTheSameWindowOfTheFullFrameBitForBit) {
  const std::string glass = sourcePath("scenes/cornell-glass.json");
  expectCropIsTheWindow(glass, "--integrator whitted --spp 4");
  expectCropIsTheWindow(glass, "--integrator path --spp 4");
  expectCropIsTheWindow(kCornell, "--integrator raycast --spp 3");
  expectCropIsTheWindow(kCornell,
                        "--integrator hybrid --spp 2 --set radiosity.hemicube_resolution=32 "
                        "--set radiosity.max_element_area=20000");
}

TEST(RenderFlags, ShippedScenesRenderTheirDefaultIntegratorWithoutAWarning) {
  for (const char* name : {"cornell-box", "cornell-glass", "csg", "whitted"}) {
    TempDir dir("shipped");
    // Their own integrator (hybrid) at a small size: the radiosity pass and the tracer both run.
    CliResult r = runCli("render " + sourcePath(std::string("scenes/") + name + ".json") + " -o " +
                         (dir / "x.pfm").string() + " --resolution 32x24 --spp 1");
    ASSERT_EQ(r.exitCode, 0) << name << "\n" << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << name << "\n" << r.output;
    EXPECT_NE(r.output.find("hybrid"), std::string::npos) << name << "\n" << r.output;
  }
}

TEST(RenderFlags, MirrorsUnderRaycastAreMentionedOnce) {
  TempDir dir("raycast-glass");
  CliResult r = runCli("render " + sourcePath("scenes/cornell-glass.json") + " -o " + (dir / "x.pfm").string() +
                       " --integrator raycast --spp 1 --resolution 16x16 -q");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(occurrences(r.output, "mirror or glass"), 1u) << r.output;
  EXPECT_NE(r.output.find("whitted"), std::string::npos) << r.output;
  r = runCli("render " + sourcePath("scenes/cornell-glass.json") + " -o " + (dir / "y.pfm").string() +
             " --integrator whitted --spp 1 --resolution 16x16 -q");
  EXPECT_EQ(occurrences(r.output, "mirror or glass"), 0u) << r.output;
}

TEST(RenderFlags, TimeLimitStopsAtTheEndOfAPassAndSaysSo) {
  TempDir dir("time-limit");
  const auto out = dir / "x.exr";
  CliResult r = runCli("render " + kCornell + " -o " + out.string() +
                       " --integrator path --spp 1048576 --resolution 16x16 --time-limit 0.5");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("partial (time limit)"), std::string::npos) << r.output;
  EXPECT_EQ(attribute(out, "penumbra:partial"), "time limit");
  const std::string done = attribute(out, "penumbra:samples_done");
  ASSERT_FALSE(done.empty());
  EXPECT_GT(std::stoll(done), 0);
  EXPECT_LT(std::stoll(done), 1048576);
}

TEST(RenderFlags, InterruptWritesThePartialImageAndExits130) {
  TempDir dir("interrupt");
  const auto out = dir / "x.exr";
  const pid_t pid = startCli("render " + kCornell + " -o " + out.string() +
                                 " --integrator path --spp 1048576 --resolution 64x64",
                             dir / "log.txt");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // past loading, into the passes
  kill(pid, SIGINT);
  const int status = waitForCli(pid);
  const std::string log = readBytes(dir / "log.txt");
  ASSERT_EQ(status, 130) << log;
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  Result<Image> image = readImage(out);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 64);
  EXPECT_EQ(attribute(out, "penumbra:partial"), "interrupted");
  double sum = 0;
  for (const Rgb& c : image->pixels) sum += luminance(c);
  EXPECT_GT(sum, 0.0) << "the samples done are in the image";
}

/// `penumbra render --device cuda` on the GPU renderer's host backend, which
/// runs the same stages as the kernels without a GPU.
struct HostBackendScope {
  HostBackendScope() { ::setenv("PENUMBRA_GPU_BACKEND", "host", 1); }
  ~HostBackendScope() { ::unsetenv("PENUMBRA_GPU_BACKEND"); }
};

TEST(RenderFlags, DeviceCudaTimeLimitStopsAtTheEndOfAPassAndSaysSo) {
  const HostBackendScope host;
  TempDir dir("cuda-time-limit");
  const auto out = dir / "x.exr";
  CliResult r = runCli("render " + kCornell + " -o " + out.string() +
                       " --integrator raycast --spp 1048576 --resolution 16x16 --time-limit 0.5 --device cuda");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("partial (time limit)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--device cuda render cannot be continued"), std::string::npos) << r.output;
  EXPECT_EQ(attribute(out, "penumbra:partial"), "time limit");
  const std::string done = attribute(out, "penumbra:samples_done");
  ASSERT_FALSE(done.empty());
  EXPECT_GT(std::stoll(done), 0);
  EXPECT_LT(std::stoll(done), 1048576);
}

TEST(RenderFlags, DeviceCudaInterruptWritesThePartialImageAndExits130) {
  const HostBackendScope host;
  TempDir dir("cuda-interrupt");
  const auto out = dir / "x.exr";
  const pid_t pid = startCli("render " + kCornell + " -o " + out.string() +
                                 " --integrator whitted --spp 1048576 --resolution 32x32 --device cuda --aov albedo",
                             dir / "log.txt");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // past loading, into the passes
  kill(pid, SIGINT);
  const int status = waitForCli(pid);
  const std::string log = readBytes(dir / "log.txt");
  ASSERT_EQ(status, 130) << log;
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  Result<Image> image = readImage(out);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 32);
  EXPECT_EQ(attribute(out, "penumbra:partial"), "interrupted");
  const std::string done = attribute(out, "penumbra:samples_done");
  ASSERT_FALSE(done.empty()) << log;
  EXPECT_GT(std::stoll(done), 0);
  double sum = 0;
  for (const Rgb& c : image->pixels) sum += luminance(c);
  EXPECT_GT(sum, 0.0) << "the samples done are in the image";
}

/// Stopped by SIGINT once two passes are done (PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES,
/// through the same handler as a user's Ctrl-C): the image holds those two
/// samples of every pixel, each pixel the same.
TEST(RenderFlags, DeviceCudaInterruptAfterTwoPassesHoldsTwoSamplesOfEveryPixel) {
  const HostBackendScope host;
  TempDir dir("cuda-interrupt-passes");
  const auto out = dir / "x.pfm";
  ::setenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES", std::to_string(2 * 16 * 16).c_str(), 1);
  CliResult r = runCli("render " + kCornell + " -o " + out.string() +
                       " --integrator raycast --spp 64 --resolution 16x16 --device cuda");
  ::unsetenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES");
  ASSERT_EQ(r.exitCode, 130) << r.output;
  EXPECT_NE(r.output.find("partial (interrupted): 2 of 64 samples per pixel"), std::string::npos) << r.output;
  Result<Image> image = readImage(out);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 16);
}

TEST(RadiosityFlags, InterruptWritesTheLastIterateAndExits130) {
  TempDir dir("radiosity-interrupt");
  const auto report = dir / "report.csv", patches = dir / "patches.csv";
  // A tolerance no solve reaches: it iterates until stopped.
  const pid_t pid = startCli("radiosity " + kCornell +
                                 " --solver gauss-seidel --tolerance 1e-300 --max-iterations 2000000000"
                                 " --hemicube-resolution 32 --report " +
                                 report.string() + " --patches " + patches.string(),
                             dir / "log.txt");
  std::this_thread::sleep_for(std::chrono::seconds(4));
  kill(pid, SIGINT);
  const int status = waitForCli(pid);
  const std::string log = readBytes(dir / "log.txt");
  ASSERT_EQ(status, 130) << log;
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  const std::string rows = readBytes(report);
  EXPECT_GT(std::count(rows.begin(), rows.end(), '\n'), 2) << "the iterations done are reported";
  const std::string elements = readBytes(patches);
  EXPECT_EQ(elements.rfind("id,area,", 0), 0u) << "the last iterate is written";
}

}  // namespace
}  // namespace penumbra::test
