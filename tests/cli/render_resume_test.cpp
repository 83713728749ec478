// End-to-end: a render interrupted by SIGINT leaves a checkpoint beside its
// partial image, `--resume` continues it to the bytes of an uninterrupted
// render, a checkpoint of another render or a damaged one is refused, and a
// render killed at any moment leaves each output either as it was or whole.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "cli/cli_runner.h"
#include "engine/image_io.h"

namespace penumbra::test {
namespace {

const std::string kCornell = sourcePath("scenes/cornell-box.json");

void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

/// The CLI run with PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES, which sends it
/// SIGINT once that many samples are done (tools/penumbra/render_command.cpp).
CliResult runInterruptedAfter(std::uint64_t samples, const std::string& arguments) {
  ::setenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES", std::to_string(samples).c_str(), 1);
  CliResult r = runCli(arguments);
  ::unsetenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES");
  return r;
}

// 40 x 30 pixels (3 x 2 tiles), 16 spp: passes [0,1) [1,2) [2,4) [4,8) [8,16).
const std::string kRender = " --integrator path --spp 16 --resolution 40x30 --aov albedo,variance -q";
constexpr std::uint64_t kPixels = 40 * 30;

TEST(RenderResume, AnInterruptedRenderContinuesToTheBytesOfAnUninterruptedOne) {
  TempDir dir("resume-bytes");
  for (const int threads : {1, 2}) {
    const std::string t = " --threads " + std::to_string(threads);
    const auto ref = dir / ("ref" + std::to_string(threads) + ".pfm");
    CliResult r = runCli("render " + kCornell + " -o " + ref.string() + kRender + t);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    // In the first pass, between passes, and half-way through the fourth.
    for (const std::uint64_t stop : {std::uint64_t(1), 2 * kPixels, 5 * kPixels + 300}) {
      for (const int resumeThreads : {1, 2}) {
        const std::string what = "stopped after " + std::to_string(stop) + " samples at " + std::to_string(threads) +
                                 " threads, continued at " + std::to_string(resumeThreads);
        const auto out = dir / "out.pfm";
        const auto checkpoint = dir / "out.pfm.penumbra-checkpoint";
        r = runInterruptedAfter(stop, "render " + kCornell + " -o " + out.string() + kRender + t);
        ASSERT_EQ(r.exitCode, 130) << what << r.output;
        EXPECT_NE(r.output.find("--resume " + checkpoint.string()), std::string::npos) << r.output;
        ASSERT_TRUE(std::filesystem::exists(checkpoint)) << what;
        ASSERT_NE(readBytes(out), readBytes(ref)) << what << ": the partial image has fewer samples";
        r = runCli("render " + kCornell + " -o " + out.string() + kRender + " --threads " +
                   std::to_string(resumeThreads) + " --resume " + checkpoint.string());
        ASSERT_EQ(r.exitCode, 0) << what << r.output;
        EXPECT_EQ(readBytes(out), readBytes(ref)) << what;
        EXPECT_EQ(readBytes(dir / "out.albedo.pfm"), readBytes(dir / ("ref" + std::to_string(threads) + ".albedo.pfm")))
            << what;
        EXPECT_EQ(readBytes(dir / "out.variance.pfm"),
                  readBytes(dir / ("ref" + std::to_string(threads) + ".variance.pfm")))
            << what;
        EXPECT_FALSE(std::filesystem::exists(checkpoint)) << what << ": a complete image needs no checkpoint";
      }
    }
  }
}

TEST(RenderResume, ATimeLimitLeavesACheckpointToo) {
  TempDir dir("resume-time-limit");
  const auto ref = dir / "ref.pfm", out = dir / "out.pfm";
  const auto checkpoint = dir / "out.pfm.penumbra-checkpoint";
  CliResult r = runCli("render " + kCornell + " -o " + ref.string() + kRender);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  // The first pass ends past any limit: it is the last.
  r = runCli("render " + kCornell + " -o " + out.string() + kRender + " --time-limit 1e-9");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("partial (time limit): 1 of 16"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(checkpoint));
  // The limit is not the render's: the continuation may drop it.
  r = runCli("render " + kCornell + " -o " + out.string() + kRender + " --resume " + checkpoint.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(readBytes(out), readBytes(ref));
}

TEST(RenderResume, ARenderThatCannotBeContinuedSaysSoAndLeavesNoStaleCheckpoint) {
  TempDir dir("resume-adaptive");
  const auto out = dir / "out.pfm";
  const auto checkpoint = dir / "out.pfm.penumbra-checkpoint";
  writeBytes(checkpoint, "a checkpoint of an older render");
  // Adaptive sampling gives each tile all its samples at once.
  CliResult r = runInterruptedAfter(1, "render " + kCornell + " -o " + out.string() +
                                           " --integrator whitted --adaptive 0.1 --spp 16 --resolution 40x30 -q");
  ASSERT_EQ(r.exitCode, 130) << r.output;
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
}

TEST(RenderResume, ACheckpointOfAnotherRenderIsRefusedNamingWhatDiffers) {
  TempDir dir("resume-other");
  const auto out = dir / "out.pfm";
  const auto checkpoint = dir / "out.pfm.penumbra-checkpoint";
  CliResult r = runInterruptedAfter(2 * kPixels, "render " + kCornell + " -o " + out.string() + kRender);
  ASSERT_EQ(r.exitCode, 130) << r.output;
  const std::string saved = readBytes(checkpoint);
  ASSERT_FALSE(saved.empty());
  const struct {
    std::string scene, flags, named;
  } cases[] = {
      {sourcePath("scenes/cornell-glass.json"), kRender, "scene_hash: the checkpoint's is 'fnv1a64:"},
      {kCornell, " --integrator path --spp 64 --resolution 40x30 --aov albedo,variance", "spp_rendered: the checkpoint's is '16', this command's '64'"},
      {kCornell, " --integrator path --spp 16 --resolution 40x30 --aov albedo", "aov: the checkpoint's is 'albedo,variance', this command's 'albedo'"},
      {kCornell, kRender + " --max-depth 2", "max_depth"},
      {kCornell, kRender + " --crop 0,0,16,16", "crop: the checkpoint's is 'none', this command's '0,0,16,16'"},
      {kCornell, " --integrator path --spp 16 --resolution 40x32 --aov albedo,variance", "resolution: the checkpoint's is '40x30', this command's '40x32'"},
      {kCornell, kRender + " --set render.seed=3", "set: the checkpoint's is 'none', this command's 'render.seed=3'"},
  };
  for (const auto& c : cases) {
    r = runCli("render " + c.scene + " -o " + (dir / "other.pfm").string() + c.flags + " --resume " + checkpoint.string());
    EXPECT_EQ(r.exitCode, 1) << c.flags << r.output;
    EXPECT_NE(r.output.find("another render"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.named << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "other.pfm")) << c.flags;
  }
  EXPECT_EQ(readBytes(checkpoint), saved) << "a refused checkpoint is left as it was";
  // The display's settings are not the render's: they may change.
  r = runCli("render " + kCornell + " -o " + (dir / "shown.pfm").string() + kRender + " --exposure 1 --tonemap aces --resume " +
             checkpoint.string());
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST(RenderResume, ADamagedCheckpointIsRefusedWithAClearMessage) {
  TempDir dir("resume-damaged");
  const auto out = dir / "out.pfm";
  const auto checkpoint = dir / "out.pfm.penumbra-checkpoint";
  CliResult r = runInterruptedAfter(2 * kPixels, "render " + kCornell + " -o " + out.string() + kRender);
  ASSERT_EQ(r.exitCode, 130) << r.output;
  const std::string whole = readBytes(checkpoint);
  const auto bad = dir / "bad.penumbra-checkpoint";
  const std::string resume = "render " + kCornell + " -o " + out.string() + kRender + " --resume " + bad.string();

  writeBytes(bad, whole.substr(0, whole.size() * 2 / 3));
  r = runCli(resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad.string()), std::string::npos) << r.output;

  std::string flipped = whole;
  flipped[whole.size() - 100] = char(flipped[whole.size() - 100] ^ 0x40);
  writeBytes(bad, flipped);
  r = runCli(resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("corrupt"), std::string::npos) << r.output;

  writeBytes(bad, "not a checkpoint at all\n");
  r = runCli(resume);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("not a penumbra render checkpoint"), std::string::npos) << r.output;

  r = runCli("render " + kCornell + " -o " + out.string() + kRender + " --resume " + (dir / "missing").string());
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("no such checkpoint file"), std::string::npos) << r.output;
}

TEST(RenderResume, ARenderKilledAtRandomMomentsLeavesEachOutputOldOrWhole) {
  TempDir dir("resume-kill");
  const auto out = dir / "out.pfm";
  const auto checkpoint = dir / "out.pfm.penumbra-checkpoint";
  // A large image of few samples, so that writing its image and checkpoint
  // (tens of MB) is much of the run and some kills fall in it.
  const int size = 1024;
  const std::string render = "render " + kCornell + " -o " + out.string() + " --integrator raycast --spp 4 --resolution " +
                             std::to_string(size) + "x" + std::to_string(size) + " -q";
  const std::string oldImage = "an older image", oldCheckpoint = "an older checkpoint";
  const auto stopAfter = std::to_string(std::uint64_t(size) * size);  // SIGINT after the first pass
  ::setenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES", stopAfter.c_str(), 1);
  const auto started = std::chrono::steady_clock::now();
  const int whole = waitForCli(startCli(render, dir / "log.txt"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(whole, 130) << readBytes(dir / "log.txt");
  const std::size_t imageBytes = readBytes(out).size(), checkpointBytes = readBytes(checkpoint).size();

  // Seeded, so that a failure can be repeated; PENUMBRA_TEST_KILL_SEED tries other moments.
  const char* seedText = std::getenv("PENUMBRA_TEST_KILL_SEED");
  const unsigned seed = seedText ? unsigned(std::strtoul(seedText, nullptr, 10)) : 2026u;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> moment(0.0, seconds);
  int killedBeforeTheImage = 0, killedBetween = 0, killedAfter = 0;
  for (int trial = 0; trial < 8; ++trial) {
    writeBytes(out, oldImage);
    writeBytes(checkpoint, oldCheckpoint);
    const double at = moment(random);
    const pid_t pid = startCli(render, dir / "log.txt");
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    kill(pid, SIGKILL);
    waitForCli(pid);
    const std::string what = "killed at " + std::to_string(at) + " s of " + std::to_string(seconds) + " (seed " +
                             std::to_string(seed) + ")";
    const std::string image = readBytes(out), saved = readBytes(checkpoint);
    const bool newImage = image != oldImage, newCheckpoint = saved != oldCheckpoint;
    if (newImage) {
      EXPECT_EQ(image.size(), imageBytes) << what;
      Result<Image> read = readImage(out);
      ASSERT_TRUE(read.ok()) << what << ": " << read.error().message;
      EXPECT_EQ(read->width, size) << what;
    }
    // The checkpoint is written after the image, so never without it.
    if (newCheckpoint) {
      EXPECT_TRUE(newImage) << what;
      EXPECT_EQ(saved.size(), checkpointBytes) << what;
      // It reads whole: a checkpoint that is read and found to be of another
      // render (another seed) is refused for that, not for its bytes.
      CliResult r = runCli("render " + kCornell + " -o " + (dir / "probe.pfm").string() +
                           " --integrator raycast --spp 4 --resolution " + std::to_string(size) + "x" +
                           std::to_string(size) + " --seed 12345 --resume " + checkpoint.string());
      EXPECT_NE(r.output.find("seed: the checkpoint's is"), std::string::npos) << what << r.output;
    }
    (newCheckpoint ? killedAfter : newImage ? killedBetween : killedBeforeTheImage)++;
  }
  ::unsetenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES");
  RecordProperty("killed_before_the_image", killedBeforeTheImage);
  RecordProperty("killed_between", killedBetween);
  RecordProperty("killed_after_both", killedAfter);
}

}  // namespace
}  // namespace penumbra::test
