// The device path against the host: the same engine functions, the same
// inputs, on both sides of the host/device line.
#include "cuda/device.h"

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cuda/smoke.h"
#include "engine/rng.h"
#include "engine/sampling.h"

namespace penumbra::cuda {
namespace {

#define SKIP_WITHOUT_CUDA_DEVICE()                                                          \
  if (deviceCount() == 0) GTEST_SKIP() << "no CUDA device: " << deviceDescription(0)      \
                                       << "; the device tests run on a machine with a GPU"

TEST(CudaDevice, CountAndDescriptionAgree) {
  const int count = deviceCount();
  EXPECT_GE(count, 0);
  const std::string description = deviceDescription(0);
  EXPECT_FALSE(description.empty());
  if (count == 0) {
    // With no device the description says why instead of naming one.
    EXPECT_TRUE(description.find("no ") == 0 || description.find("not compiled") != std::string::npos) << description;
  } else {
    EXPECT_NE(description.find("sm_"), std::string::npos) << description;
    EXPECT_NE(deviceDescription(count).find("no CUDA device"), std::string::npos) << "one past the last device";
  }
}

TEST(CudaDevice, NoDeviceIsAnErrorNotACrash) {
  if (deviceCount() > 0) GTEST_SKIP() << "a device is present: " << deviceDescription(0);
  const Result<std::vector<float>> t = intersectSpheresOnDevice({Sphere{Vec3(0.0f), 1.0f}}, {Ray{}});
  ASSERT_FALSE(t.ok());
  EXPECT_FALSE(t.error().message.empty());
}

TEST(CudaSmoke, KnownHitsOnTheDevice) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const std::vector<Sphere> spheres = {{Vec3(0.0f), 1.0f}};
  std::vector<Ray> rays(4);
  rays[0] = {Vec3(0, 0, -10), 0.0f, Vec3(0, 0, 1), kInfinity};  // enters at 9 (c/q = 99/11, exact)
  rays[1] = {Vec3(0, 0, 0), 0.0f, Vec3(0, 0, 1), kInfinity};    // from the centre: leaves at 1
  rays[2] = {Vec3(5, 0, -10), 0.0f, Vec3(0, 0, 1), kInfinity};  // passes beside
  rays[3] = {Vec3(0, 0, -10), 0.0f, Vec3(0, 0, 1), 5.0f};       // stops short
  const Result<std::vector<float>> t = intersectSpheresOnDevice(spheres, rays);
  ASSERT_TRUE(t.ok()) << t.error().message;
  const std::vector<float>& nearest = t.value();
  ASSERT_EQ(nearest.size(), 4u);
  EXPECT_EQ(nearest[0], 9.0f);
  EXPECT_EQ(nearest[1], 1.0f);
  EXPECT_EQ(nearest[2], kInfinity);
  EXPECT_EQ(nearest[3], kInfinity);
}

TEST(CudaSmoke, DeviceMatchesHostBitForBit) {
  SKIP_WITHOUT_CUDA_DEVICE();
  // 64 spheres of assorted radii on a grid, 20000 seeded rays from inside
  // and outside them in all directions: hits, misses, grazes, exits.
  Pcg32 rng(20240601, 7);
  std::vector<Sphere> spheres;
  for (int i = 0; i < 64; ++i) {
    const Vec3 cell(float(i % 4), float((i / 4) % 4), float(i / 16));
    spheres.push_back({3.0f * cell, 0.3f + 0.9f * rng.nextFloat()});
  }
  std::vector<Ray> rays;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 origin = Vec3(-3.0f) + 15.0f * Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
    const Vec3 direction = sampleUniformSphere(Vec2(rng.nextFloat(), rng.nextFloat())) * (0.5f + rng.nextFloat());
    rays.push_back({origin, 0.0f, direction, kInfinity});
  }

  const Result<std::vector<float>> result = intersectSpheresOnDevice(spheres, rays);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const std::vector<float>& device = result.value();
  ASSERT_EQ(device.size(), rays.size());

  // Bit for bit: every operation on the way is one IEEE-754 rounding on both
  // sides (+ - * / and sqrt are correctly rounded on the GPU as on x86-64 SSE,
  // and smoke.cu is built with --fmad=false, so nvcc fuses no a*b+c that the
  // host rounds twice). A difference means the headers compute differently
  // in device code, which is what this test is for.
  int hits = 0, mismatches = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const float host = closestSphereHit(spheres.data(), int(spheres.size()), rays[i]);
    if (host != kInfinity) ++hits;
    if (std::bit_cast<std::uint32_t>(host) != std::bit_cast<std::uint32_t>(device[i])) {
      if (++mismatches <= 10) ADD_FAILURE() << "ray " << i << ": host " << host << ", device " << device[i];
    }
  }
  EXPECT_EQ(mismatches, 0);
  // The scene must exercise both outcomes, or the comparison proves little.
  EXPECT_GT(hits, 2000);
  EXPECT_LT(hits, int(rays.size()) - 2000);
}

}  // namespace
}  // namespace penumbra::cuda
