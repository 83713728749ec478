// The wide-layout kernels against the same traversal on the host: built
// without FMA contraction, they must give the host's answers bit for bit.
#include "cuda/traverse_wide.h"

#include <bit>
#include <vector>

#include <gtest/gtest.h>

#include "cuda/device.h"
#include "cuda/ray_sets.h"
#include "cuda/test_scenes.h"
#include "gpu_test_support.h"

namespace penumbra::cuda {
namespace {

GpuWideBvh buildWideFor(const std::vector<Vec3>& vertices) {
  Result<GpuBvh> binary = buildGpuBvh(vertices);
  EXPECT_TRUE(binary.ok());
  Result<GpuWideBvh> wide = buildGpuWideBvh(binary.value());
  EXPECT_TRUE(wide.ok()) << (wide.ok() ? "" : wide.error().message);
  return std::move(wide).value();
}

TEST(TraceWideKernels, NoDeviceIsAnErrorNotACrash) {
  if (deviceCount() > 0) GTEST_SKIP() << "a device is present: " << deviceDescription(0);
  const GpuWideBvh wide = buildWideFor({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  const std::vector<Ray> rays = {Ray{Vec3(0.2f, 0.2f, 1.0f), 0.0f, Vec3(0, 0, -1)}};
  EXPECT_FALSE(traceClosestWide(wide, rays).ok());
  EXPECT_FALSE(traceAnyWide(wide, rays).ok());
  EXPECT_FALSE(timeTraceWide(wide, rays, TraceQuery::Any).ok());
}

TEST(TraceWideKernels, SingleTriangleClosedForm) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const GpuWideBvh wide = buildWideFor({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  test::expectSingleTriangleClosedForm(
      [&](const std::vector<Ray>& rays, TraceScheduling s) { return traceClosestWide(wide, rays, s); },
      [&](const std::vector<Ray>& rays, TraceScheduling s) { return traceAnyWide(wide, rays, s); });
  const std::vector<Ray> rays = {Ray{Vec3(0.25f, 0.5f, 2.0f), 0.0f, Vec3(0, 0, -1)}};
  EXPECT_FALSE(traceClosestWide(wide, rays, TraceScheduling::PersistentWithContraction).ok());
}

/// Kernel answers equal to the host's, ray for ray and bit for bit, on every
/// ray kind, for both schedulings; and the timed path runs.
void expectKernelsMatchHost(const Scene& scene, int mergeLeavesUpTo) {
  SCOPED_TRACE(mergeLeavesUpTo ? "leaves merged up to 4 triangles" : "binary leaves");
  const TriangleSoup soup = flattenScene(scene);
  const Result<GpuBvh> binary = buildGpuBvh(soup.vertices);
  ASSERT_TRUE(binary.ok());
  const Result<GpuWideBvh> built = buildGpuWideBvh(binary.value(), {mergeLeavesUpTo});
  ASSERT_TRUE(built.ok()) << built.error().message;
  const GpuWideBvh& wide = built.value();
  const std::vector<Ray> primary = primaryRays(scene.camera, 256, 256);
  const std::vector<GpuHit> primaryHits = traceClosestWideOnHost(wide, primary);
  std::vector<ReferenceHit> reference(primaryHits.size());
  for (std::size_t i = 0; i < primaryHits.size(); ++i) reference[i] = {primaryHits[i].t, primaryHits[i].triangle};
  std::vector<Ray> rays = primary;
  auto append = [&](const std::vector<Ray>& more) { rays.insert(rays.end(), more.begin(), more.end()); };
  append(shadowRays(soup, primary, reference, scene.bounds(), 8));
  append(diffuseRays(soup, primary, reference, 3));
  for (HardRayKind kind : {HardRayKind::StartOnSurface, HardRayKind::Grazing, HardRayKind::AtEdgeOrVertex,
                           HardRayKind::AlongEdge})
    append(hardRays(soup, kind, 10000, 4));
  const std::vector<GpuHit> host = traceClosestWideOnHost(wide, rays);
  const std::vector<std::uint8_t> hostAny = traceAnyWideOnHost(wide, rays);
  for (TraceScheduling scheduling : {TraceScheduling::OneRayPerThread, TraceScheduling::PersistentThreads}) {
    const Result<std::vector<GpuHit>> gpu = traceClosestWide(wide, rays, scheduling);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    std::size_t differ = 0, first = rays.size();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const GpuHit& a = host[i];
      const GpuHit& b = gpu.value()[i];
      const bool same = a.triangle == b.triangle && std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) &&
                        std::bit_cast<std::uint32_t>(a.u) == std::bit_cast<std::uint32_t>(b.u) &&
                        std::bit_cast<std::uint32_t>(a.v) == std::bit_cast<std::uint32_t>(b.v);
      if (!same && differ++ == 0) first = i;
    }
    EXPECT_EQ(differ, 0u) << "closest: kernel vs host differ on " << differ << " of " << rays.size()
                          << " rays, first " << first;
    const Result<std::vector<std::uint8_t>> any = traceAnyWide(wide, rays, scheduling);
    ASSERT_TRUE(any.ok()) << any.error().message;
    std::size_t anyDiffer = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) anyDiffer += hostAny[i] != any.value()[i];
    EXPECT_EQ(anyDiffer, 0u) << "any hit: kernel vs host differ on " << anyDiffer << " of " << rays.size() << " rays";
  }
  for (TraceQuery query : {TraceQuery::Closest, TraceQuery::Any}) {
    const Result<TraceTiming> timing = timeTraceWide(wide, primary, query, {TraceScheduling::PersistentThreads, 1, 3});
    ASSERT_TRUE(timing.ok()) << timing.error().message;
    EXPECT_GT(timing.value().medianMs, 0.0);
    EXPECT_EQ(timing.value().repeats, 3);
  }
}

TEST(TraceWideKernels, MatchTheHostOnAClosedMesh) {
  SKIP_WITHOUT_CUDA_DEVICE();
  for (int merge : {0, 4}) expectKernelsMatchHost(makeBumpySphereScene(100000), merge);
}

TEST(TraceWideKernels, MatchTheHostOnARandomSoup) {
  SKIP_WITHOUT_CUDA_DEVICE();
  for (int merge : {0, 4}) expectKernelsMatchHost(makeTriangleSoupScene(100000, 21), merge);
}

}  // namespace
}  // namespace penumbra::cuda
