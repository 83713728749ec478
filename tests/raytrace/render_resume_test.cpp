// A render stopped early and continued from its sums (RenderOptions::resume,
// raytrace/checkpoint.h) makes the image of a render never stopped, bit for
// bit, whatever pass or tile it stopped at and whatever the thread counts;
// a checkpoint of another render, or a damaged one, is refused.
#include "raytrace/checkpoint.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "engine/setting_names.h"
#include "raytrace/renderer.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

/// A noisy image: a room lit by a small area light, rendered by the path
/// tracer, so that every sample changes every pixel.
Scene noisyRoom() {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.73f));
  const MaterialId red = addDiffuse(scene, "red", Rgb(0.63f, 0.06f, 0.05f));
  const MaterialId lamp = addEmitter(scene, "lamp", Rgb(17, 12, 4));
  addPolygon(scene, {{0, 0, 0}, {0, 0, 5}, {5, 0, 5}, {5, 0, 0}}, white);
  addPolygon(scene, {{0, 5, 0}, {5, 5, 0}, {5, 5, 5}, {0, 5, 5}}, white);
  addPolygon(scene, {{0, 0, 0}, {5, 0, 0}, {5, 5, 0}, {0, 5, 0}}, white);
  addPolygon(scene, {{0, 0, 0}, {0, 5, 0}, {0, 5, 5}, {0, 0, 5}}, red);
  addPolygon(scene, {{2, 4.99f, 2}, {3, 4.99f, 2}, {3, 4.99f, 3}, {2, 4.99f, 3}}, lamp);
  addShape(scene, Sphere{Vec3(1.5f, 1, 2), 1}, white);
  // 50 x 40 pixels: 4 x 3 tiles of 16, the last column and row narrower.
  scene.camera = lookingAt(Vec3(2.5f, 2.5f, 12), Vec3(2.5f, 2.5f, 0), Vec3(0, 1, 0), 30.0f, 50, 40);
  scene.render.integrator = "path";
  scene.render.spp = 16;  // passes [0,1) [1,2) [2,4) [4,8) [8,16)
  scene.render.seed = 7;
  return scene;
}

RenderOptions options(const Scene& scene, int threads) {
  RenderOptions o;
  o.settings = scene.render;
  o.threads = threads;
  o.showProgress = false;
  o.aovs = AovSet::parse("alpha,albedo,normal,depth,variance").value();
  return o;
}

/// Every byte of the beauty image and of every layer.
void expectSameBits(const Image& a, const Image& b, const std::string& what) {
  ASSERT_EQ(a.width, b.width) << what;
  ASSERT_EQ(a.height, b.height) << what;
  ASSERT_EQ(a.pixels.size(), b.pixels.size()) << what;
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgb)), 0) << what;
  ASSERT_EQ(a.layers.size(), b.layers.size()) << what;
  for (std::size_t i = 0; i < a.layers.size(); ++i) {
    ASSERT_EQ(a.layers[i].values.size(), b.layers[i].values.size()) << what << " " << a.layers[i].name;
    EXPECT_EQ(std::memcmp(a.layers[i].values.data(), b.layers[i].values.data(), a.layers[i].values.size() * sizeof(float)), 0)
        << what << " " << a.layers[i].name;
  }
}

/// The render stopped once `stopAfter` samples (over the whole window) are done.
RenderOutput stoppedAfter(const Scene& scene, int threads, std::uint64_t stopAfter, const RenderState* resume = nullptr) {
  CancelToken cancel;
  RenderOptions o = options(scene, threads);
  o.cancel = &cancel;
  o.keepState = true;
  o.resume = resume;
  o.onProgress = [&](std::uint64_t done, std::uint64_t) {
    if (done >= stopAfter) cancel.request();
  };
  Result<RenderOutput> out = render(scene, o);
  EXPECT_TRUE(out.ok()) << out.error().message;
  return std::move(out.value());
}

Image continued(const Scene& scene, int threads, const RenderState& state) {
  RenderOptions o = options(scene, threads);
  o.resume = &state;
  Result<RenderOutput> out = render(scene, o);
  EXPECT_TRUE(out.ok()) << out.error().message;
  EXPECT_FALSE(out->partial());
  return std::move(out->image);
}

class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {}
  ~TempFile() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string bytesOf(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

TEST(RendererResume, ContinuedRenderIsBitIdenticalWhereverItStopped) {
  const Scene scene = noisyRoom();
  const Image reference = render(scene, options(scene, 2)).value().image;
  const std::uint64_t pixels = 50 * 40;
  const std::uint64_t lastPassTile = 16 * 16 * 8;  // the most samples one tile adds in the last pass
  // Within the first pass, at a pass boundary, half-way through later passes,
  // and one tile short of the end.
  for (const std::uint64_t oneThreadStop : {std::uint64_t(1), pixels, 2 * pixels + 300, 5 * pixels, 9 * pixels + 1000,
                                            16 * pixels - lastPassTile}) {
    for (const auto& [stopThreads, resumeThreads] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{1, 2}, std::pair{2, 1}}) {
      // A tile once begun is finished: at two threads the other thread may
      // already be on the last tile when the stop comes one tile short, and
      // the render ends whole. A tile earlier, one tile is always left.
      const std::uint64_t stop = oneThreadStop == 16 * pixels - lastPassTile
                                     ? 16 * pixels - std::uint64_t(stopThreads) * lastPassTile
                                     : oneThreadStop;
      const std::string what = "stopped after " + std::to_string(stop) + " samples at " + std::to_string(stopThreads) +
                               " threads, continued at " + std::to_string(resumeThreads);
      RenderOutput stopped = stoppedAfter(scene, stopThreads, stop);
      ASSERT_EQ(stopped.completion, Completion::Cancelled) << what;
      ASSERT_TRUE(stopped.state.has_value()) << what;
      expectSameBits(continued(scene, resumeThreads, *stopped.state), reference, what);
    }
  }
}

TEST(RendererResume, EverySamplerContinuesBitIdentically) {
  // The test above runs the path tracer's default, sobol; the PCG samplers'
  // points too depend on the sample index alone.
  Scene scene = noisyRoom();
  const Image sobol = render(scene, options(scene, 2)).value().image;
  for (const SamplerKind sampler : {SamplerKind::Independent, SamplerKind::Stratified}) {
    scene.render.sampler = sampler;
    const Image reference = render(scene, options(scene, 2)).value().image;
    ASSERT_NE(std::memcmp(reference.pixels.data(), sobol.pixels.data(), reference.pixels.size() * sizeof(Rgb)), 0)
        << "the sampler changed nothing";
    const std::uint64_t pixels = 50 * 40;
    for (const std::uint64_t stop : {std::uint64_t(1), 2 * pixels + 300, 9 * pixels + 1000}) {
      for (const auto& [stopThreads, resumeThreads] : {std::pair{1, 2}, std::pair{2, 1}}) {
        const std::string what = std::string(settingName(sampler)) + ", stopped after " + std::to_string(stop) +
                                 " samples at " + std::to_string(stopThreads) + " threads, continued at " +
                                 std::to_string(resumeThreads);
        RenderOutput stopped = stoppedAfter(scene, stopThreads, stop);
        ASSERT_EQ(stopped.completion, Completion::Cancelled) << what;
        ASSERT_TRUE(stopped.state.has_value()) << what;
        expectSameBits(continued(scene, resumeThreads, *stopped.state), reference, what);
      }
    }
  }
}

TEST(RendererResume, AHalfWayPassLeavesTilesWithDifferentSampleCounts) {
  // What the bit-identity above rests on: the tiles of a pass cut short keep
  // their own counts, and the continued render skips the pass only for those
  // that have it.
  const Scene scene = noisyRoom();
  RenderOutput stopped = stoppedAfter(scene, 1, 4 * 50 * 40 + 16 * 16 * 4 * 2);
  ASSERT_TRUE(stopped.state.has_value());
  std::uint32_t fewest = 1000, most = 0;
  for (const TileSums& tile : stopped.state->tiles) {
    fewest = std::min(fewest, tile.samplesDone);
    most = std::max(most, tile.samplesDone);
  }
  EXPECT_EQ(fewest, 4u);
  EXPECT_EQ(most, 8u);
  EXPECT_EQ(stopped.samplesAll, 4u);
  EXPECT_EQ(stopped.samplesMost, 8u);
}

TEST(RendererResume, ARenderStoppedTwiceContinuesToTheSameImage) {
  const Scene scene = noisyRoom();
  const Image reference = render(scene, options(scene, 2)).value().image;
  RenderOutput first = stoppedAfter(scene, 2, 3 * 50 * 40);
  ASSERT_TRUE(first.state.has_value());
  RenderOutput second = stoppedAfter(scene, 1, 10 * 50 * 40, &*first.state);
  ASSERT_EQ(second.completion, Completion::Cancelled);
  ASSERT_TRUE(second.state.has_value());
  EXPECT_GE(second.samplesAll, 4u);
  expectSameBits(continued(scene, 2, *second.state), reference, "stopped twice");
}

TEST(RendererResume, ATimeLimitKeepsTheSumsToo) {
  Scene scene = noisyRoom();
  scene.render.spp = 1024;
  RenderOptions o = options(scene, 2);
  o.keepState = true;
  o.timeLimitSeconds = 1e-9;  // the first pass is the last
  Result<RenderOutput> stopped = render(scene, o);
  ASSERT_TRUE(stopped.ok()) << stopped.error().message;
  ASSERT_EQ(stopped->completion, Completion::TimeLimit);
  ASSERT_TRUE(stopped->state.has_value());
  EXPECT_EQ(stopped->samplesAll, 1u);
  // Continued to 1024 spp would be slow; the same sums continued under the
  // same limit take exactly the next pass, as an unstopped render's first two.
  RenderOptions again = o;
  again.resume = &*stopped->state;
  Result<RenderOutput> next = render(scene, again);
  ASSERT_TRUE(next.ok()) << next.error().message;
  EXPECT_EQ(next->samplesAll, 2u);
  EXPECT_EQ(next->stats.number("render.resumed_from"), 1.0);
}

TEST(RendererResume, SumsOfAnotherWindowOrSampleCountAreRefused) {
  const Scene scene = noisyRoom();
  RenderOutput stopped = stoppedAfter(scene, 2, 3 * 50 * 40);
  ASSERT_TRUE(stopped.state.has_value());

  RenderOptions cropped = options(scene, 2);
  cropped.crop = TileRect{0, 0, 32, 32};
  cropped.resume = &*stopped.state;
  Result<RenderOutput> r = render(scene, cropped);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("window 0,0,50,40"), std::string::npos) << r.error().message;

  Scene more = scene;
  more.render.spp = 64;
  RenderOptions o = options(more, 2);
  o.resume = &*stopped.state;
  r = render(more, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("16 samples per pixel, this one 64"), std::string::npos) << r.error().message;

  RenderOptions fewerAovs = options(scene, 2);
  fewerAovs.aovs = AovSet{};
  fewerAovs.resume = &*stopped.state;
  r = render(scene, fewerAovs);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("AOVs"), std::string::npos) << r.error().message;
}

TEST(RendererResume, ACheckpointFileRestoresTheSumsExactly) {
  const Scene scene = noisyRoom();
  const Image reference = render(scene, options(scene, 1)).value().image;
  RenderOutput stopped = stoppedAfter(scene, 2, 6 * 50 * 40 + 700);
  ASSERT_TRUE(stopped.state.has_value());
  TempFile file("penumbra-checkpoint-roundtrip");
  const RenderIdentity id = renderIdentity(scene, options(scene, 2));
  ASSERT_TRUE(writeCheckpoint(file.path(), RenderCheckpoint{id, *stopped.state}).ok());
  Result<RenderCheckpoint> read = readCheckpoint(file.path());
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->identity, id);
  expectSameBits(continued(scene, 1, read->state), reference, "through the file");
}

TEST(RendererResume, TheIdentityNamesEverySettingThatDiffers) {
  const Scene scene = noisyRoom();
  const RenderIdentity id = renderIdentity(scene, options(scene, 1));
  EXPECT_TRUE(checkSameRender(id, id).ok());
  Scene other = scene;
  other.render.maxDepth = scene.render.maxDepth + 1;
  other.render.seed = 8;
  other.render.sampler = SamplerKind::Stratified;  // the path tracer's default is sobol
  other.render.exposure = 2.0f;  // the display's alone: no difference
  const Status s = checkSameRender(id, renderIdentity(other, options(other, 1)));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("max_depth: the checkpoint's is '" + std::to_string(scene.render.maxDepth) +
                             "', this command's '" + std::to_string(other.render.maxDepth) + "'"),
            std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("seed: the checkpoint's is '7', this command's '8'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("sampler: the checkpoint's is 'sobol', this command's 'stratified'"), std::string::npos)
      << s.message();
  EXPECT_EQ(s.message().find("exposure"), std::string::npos) << s.message();

  RenderOptions cropped = options(scene, 1);
  cropped.crop = TileRect{0, 0, 8, 8};
  const Status c = checkSameRender(id, renderIdentity(scene, cropped));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("crop: the checkpoint's is 'none', this command's '0,0,8,8'"), std::string::npos)
      << c.message();
}

TEST(RendererResume, ADamagedCheckpointIsRefusedWithWhatIsWrong) {
  const Scene scene = noisyRoom();
  RenderOutput stopped = stoppedAfter(scene, 2, 3 * 50 * 40);
  ASSERT_TRUE(stopped.state.has_value());
  TempFile file("penumbra-checkpoint-damaged");
  ASSERT_TRUE(writeCheckpoint(file.path(), RenderCheckpoint{renderIdentity(scene, options(scene, 2)), *stopped.state}).ok());
  const std::string whole = bytesOf(file.path());
  ASSERT_GT(whole.size(), 1000u);
  const auto refusal = [&](const std::string& bytes) {
    writeBytes(file.path(), bytes);
    Result<RenderCheckpoint> r = readCheckpoint(file.path());
    return r.ok() ? std::string("accepted") : r.error().message;
  };
  for (const std::size_t keep : {std::size_t(0), std::size_t(10), std::size_t(200), whole.size() / 2, whole.size() - 1}) {
    const std::string message = refusal(whole.substr(0, keep));
    EXPECT_NE(message, "accepted") << "truncated to " << keep;
    EXPECT_NE(message.find(file.path().string()), std::string::npos) << message;
    EXPECT_TRUE(message.find("truncated") != std::string::npos || message.find("not a penumbra render checkpoint") != std::string::npos)
        << message;
  }
  // One bit of one sum.
  std::string flipped = whole;
  flipped[whole.size() / 2] = char(flipped[whole.size() / 2] ^ 1);
  EXPECT_NE(refusal(flipped).find("checksum"), std::string::npos) << refusal(flipped);
  std::string newer = whole;
  newer.replace(newer.find("version 1"), 9, "version 9");
  EXPECT_NE(refusal(newer).find("format version 9; this penumbra reads version 1"), std::string::npos) << refusal(newer);
  EXPECT_NE(refusal("P3\n2 2\n").find("not a penumbra render checkpoint"), std::string::npos);
  std::filesystem::remove(file.path());
  EXPECT_NE(refusal("").find("not a penumbra"), std::string::npos);
  std::filesystem::remove(file.path());
  Result<RenderCheckpoint> missing = readCheckpoint(file.path());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no such checkpoint file"), std::string::npos) << missing.error().message;
  // Restored but intact: the same file reads again.
  writeBytes(file.path(), whole);
  EXPECT_TRUE(readCheckpoint(file.path()).ok());
}

}  // namespace
}  // namespace penumbra::test
