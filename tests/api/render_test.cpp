// render() through the public header: Device::Cuda (on the GPU renderer's
// host backend, PENUMBRA_GPU_BACKEND=host, so that no GPU is needed) takes
// the progress callback, the cancellation token, the time limit and the
// AOVs as Device::Cpu does.
#include <gtest/gtest.h>
#include <penumbra/penumbra.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

namespace {

namespace pa = penumbra::api;

struct HostBackend {
  HostBackend() { ::setenv("PENUMBRA_GPU_BACKEND", "host", 1); }
  ~HostBackend() { ::unsetenv("PENUMBRA_GPU_BACKEND"); }
};

pa::Scene cornell(int spp) {
  pa::Result<pa::Scene> scene =
      pa::Scene::load(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json",
                      {"camera.resolution=[16,16]", "render.integrator=raycast", "render.spp=" + std::to_string(spp)});
  EXPECT_TRUE(scene.ok()) << scene.message();
  return scene.value();
}

TEST(ApiRender, CudaProgressRisesToOne) {
  const HostBackend host;
  pa::RenderOptions o;
  o.device = pa::Device::Cuda;
  std::mutex lock;
  std::vector<double> fractions;
  o.progress = [&](double f) {
    std::lock_guard<std::mutex> guard(lock);
    fractions.push_back(f);
  };
  pa::Result<pa::Image> image = pa::render(cornell(16), o);
  ASSERT_TRUE(image.ok()) << image.message();
  EXPECT_FALSE(image->partial);
  EXPECT_EQ(image->samples, 16u);
  ASSERT_FALSE(fractions.empty());
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GT(fractions[i], fractions[i - 1]);
  EXPECT_EQ(fractions.back(), 1.0);
}

TEST(ApiRender, CudaCancelReturnsThePassesDoneMarkedPartial) {
  const HostBackend host;
  pa::RenderOptions o;
  o.device = pa::Device::Cuda;
  o.cancel.emplace();
  const pa::CancelToken token = *o.cancel;
  o.progress = [token](double f) {
    if (f >= 2.0 / 16.0) token.cancel();  // after the passes [0,1) and [1,2)
  };
  pa::Result<pa::Image> image = pa::render(cornell(16), o);
  ASSERT_TRUE(image.ok()) << image.message();
  EXPECT_TRUE(image->partial);
  EXPECT_EQ(image->samples, 2u);
  EXPECT_NE(image->statsJson.find("cancelled"), std::string::npos) << image->statsJson;
}

TEST(ApiRender, CudaTimeLimitStopsAtTheEndOfAPass) {
  const HostBackend host;
  pa::RenderOptions o;
  o.device = pa::Device::Cuda;
  o.timeLimitSeconds = 1e-9;
  pa::Result<pa::Image> image = pa::render(cornell(64), o);
  ASSERT_TRUE(image.ok()) << image.message();
  EXPECT_TRUE(image->partial);
  EXPECT_EQ(image->samples, 1u);
}

TEST(ApiRender, CudaAovsAreTheCpusLayers) {
  const HostBackend host;
  pa::RenderOptions o;
  o.aovs = "alpha,albedo,normal,depth,variance";
  pa::Result<pa::Image> cpu = pa::render(cornell(4), o);
  o.device = pa::Device::Cuda;
  pa::Result<pa::Image> gpu = pa::render(cornell(4), o);
  ASSERT_TRUE(cpu.ok()) << cpu.message();
  ASSERT_TRUE(gpu.ok()) << gpu.message();
  ASSERT_EQ(gpu->aovs.size(), 5u);
  for (std::size_t l = 0; l < 5; ++l) {
    EXPECT_EQ(gpu->aovs[l].name, cpu->aovs[l].name);
    EXPECT_EQ(gpu->aovs[l].channels, cpu->aovs[l].channels);
    ASSERT_EQ(gpu->aovs[l].pixels.size(), cpu->aovs[l].pixels.size());
  }
  // The first hits agree to float rounding but where a ray grazing an edge takes the other wall.
  for (const char* name : {"alpha", "albedo", "normal"}) {
    const pa::Layer* a = cpu->layer(name);
    const pa::Layer* b = gpu->layer(name);
    ASSERT_TRUE(a && b);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a->pixels.size(); ++i) differing += std::fabs(a->pixels[i] - b->pixels[i]) > 1e-5f;
    EXPECT_LE(differing, 3u) << name;
  }
}

}  // namespace

namespace {

TEST(ApiRender, CudaRefusesASamplerItDoesNotDraw) {
  // The GPU draws as the stratified sampler does; an embedding program that
  // asks for another gets the CLI's message, not an image of other samples.
  const HostBackend host;
  pa::Result<pa::Scene> scene =
      pa::Scene::load(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json",
                      {"camera.resolution=[16,16]", "render.integrator=raycast", "render.sampler=\"sobol\""});
  ASSERT_TRUE(scene.ok()) << scene.message();
  pa::RenderOptions o;
  o.device = pa::Device::Cuda;
  pa::Result<pa::Image> image = pa::render(scene.value(), o);
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.message().find("--sampler stratified"), std::string::npos) << image.message();
}

}  // namespace
