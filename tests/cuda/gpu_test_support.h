#pragma once
// What the device tests share: skipping on a machine without a CUDA device,
// the Cornell box they run on, and the one-triangle check of both node
// layouts' kernels.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cuda/device.h"
#include "cuda/traverse.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"

/// Skips the test, saying why, when no CUDA device is present.
#define SKIP_WITHOUT_CUDA_DEVICE()                                                                         \
  if (::penumbra::cuda::deviceCount() == 0)                                                                \
  GTEST_SKIP() << "no CUDA device: " << ::penumbra::cuda::deviceDescription(0)                             \
               << "; the device tests run on a machine with a GPU"

namespace penumbra::test {

/// scenes/cornell-box.json as shipped; a loading failure fails the test.
inline Scene cornellBox() {
  Diagnostics diagnostics;
  Result<Scene> scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  return std::move(scene.value());
}

/// The triangle (0,0,0), (1,0,0), (0,1,0) traced by `closest(rays, scheduling)`
/// and `any(rays, scheduling)` with both schedulings: straight down from z = 2
/// onto (0.25, 0.5) is a hit at t = 2 with u = x, v = y; onto (0.6, 0.6),
/// outside x + y = 1, a miss.
template <class Closest, class Any>
void expectSingleTriangleClosedForm(Closest&& closest, Any&& any) {
  using cuda::GpuHit;
  using cuda::TraceScheduling;
  const std::vector<Ray> rays = {Ray{Vec3(0.25f, 0.5f, 2.0f), 0.0f, Vec3(0, 0, -1)},
                                 Ray{Vec3(0.6f, 0.6f, 2.0f), 0.0f, Vec3(0, 0, -1)}};
  for (TraceScheduling scheduling : {TraceScheduling::OneRayPerThread, TraceScheduling::PersistentThreads}) {
    const Result<std::vector<GpuHit>> hits = closest(rays, scheduling);
    ASSERT_TRUE(hits.ok()) << hits.error().message;
    EXPECT_EQ(hits.value()[0].triangle, 0u);
    EXPECT_FLOAT_EQ(hits.value()[0].t, 2.0f);
    EXPECT_FLOAT_EQ(hits.value()[0].u, 0.25f);
    EXPECT_FLOAT_EQ(hits.value()[0].v, 0.5f);
    EXPECT_EQ(hits.value()[1].triangle, GpuHit::kNoHit);
    const Result<std::vector<std::uint8_t>> occluded = any(rays, scheduling);
    ASSERT_TRUE(occluded.ok()) << occluded.error().message;
    EXPECT_EQ(occluded.value()[0], 1);
    EXPECT_EQ(occluded.value()[1], 0);
  }
}

}  // namespace penumbra::test
