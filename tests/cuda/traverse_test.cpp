// The traversal kernels against Embree and against the same code on the host.
#include "cuda/traverse.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cuda/device.h"
#include "embree_reference.h"
#include "engine/rng.h"
#include "gpu_test_support.h"
#include "validation/hit_compare.h"
#include "validation/ray_sets.h"
#include "validation/test_scenes.h"

namespace penumbra::cuda {
namespace {

TEST(TraceKernels, NoDeviceIsAnErrorNotACrash) {
  if (deviceCount() > 0) GTEST_SKIP() << "a device is present: " << deviceDescription(0);
  const Result<GpuBvh> bvh = buildGpuBvh({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  ASSERT_TRUE(bvh.ok());
  EXPECT_FALSE(traceClosest(bvh.value(), {Ray{Vec3(0.2f, 0.2f, 1.0f), 0.0f, Vec3(0, 0, -1)}}).ok());
  EXPECT_FALSE(traceAny(bvh.value(), {Ray{Vec3(0.2f, 0.2f, 1.0f), 0.0f, Vec3(0, 0, -1)}}).ok());
}

TEST(TraceKernels, SingleTriangleClosedForm) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const Result<GpuBvh> bvh = buildGpuBvh({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  ASSERT_TRUE(bvh.ok());
  test::expectSingleTriangleClosedForm(
      [&](const std::vector<Ray>& rays, TraceScheduling s) { return traceClosest(bvh.value(), rays, s); },
      [&](const std::vector<Ray>& rays, TraceScheduling s) { return traceAny(bvh.value(), rays, s); });
}

void expectKernelsAgree(const Scene& scene) {
  const TriangleSoup soup = flattenScene(scene);
  const Result<GpuBvh> bvh = buildGpuBvh(soup.vertices);
  ASSERT_TRUE(bvh.ok());
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  ASSERT_TRUE(embree.ok()) << embree.error().message;
  const std::vector<Ray> primary = primaryRays(scene.camera, 256, 256);
  const std::vector<ReferenceHit> primaryHits = embreeClosest(*embree.value(), soup, primary);
  std::vector<Ray> rays = primary;
  const std::vector<Ray> diffuse = diffuseRays(soup, primary, primaryHits, 3);
  rays.insert(rays.end(), diffuse.begin(), diffuse.end());
  const std::vector<ReferenceHit> reference = embreeClosest(*embree.value(), soup, rays);
  // Hard rays (at edges, vertices, grazing) are compared with the host
  // traversal only: there Embree's test is not watertight (bvh_build_test.cpp).
  std::vector<Ray> hard = hardRays(soup, HardRayKind::AtEdgeOrVertex, 10000, 4);
  const std::vector<Ray> grazing = hardRays(soup, HardRayKind::Grazing, 10000, 4);
  hard.insert(hard.end(), grazing.begin(), grazing.end());
  const std::vector<GpuHit> host = traceClosestOnHost(bvh.value(), hard);
  for (TraceScheduling scheduling : {TraceScheduling::OneRayPerThread, TraceScheduling::PersistentThreads,
                                     TraceScheduling::PersistentSpeculative}) {
    const Result<std::vector<GpuHit>> gpu = traceClosest(bvh.value(), rays, scheduling);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    HitComparison c = compareClosestHits(reference, gpu.value());
    arbitrateClosestHits(c, soup.vertices, rays, reference, gpu.value());
    EXPECT_TRUE(c.acceptable()) << c.summary();
    // The kernel runs the host's code, built without FMA contraction
    // (cuda/CMakeLists.txt): the same roundings, so the same answers.
    const Result<std::vector<GpuHit>> gpuHard = traceClosest(bvh.value(), hard, scheduling);
    ASSERT_TRUE(gpuHard.ok()) << gpuHard.error().message;
    std::vector<ReferenceHit> hostAsReference(host.size());
    for (std::size_t i = 0; i < host.size(); ++i) hostAsReference[i] = {host[i].t, host[i].triangle};
    const HitComparison h = compareClosestHits(hostAsReference, gpuHard.value());
    EXPECT_EQ(h.mismatches + h.ties, 0u) << "kernel vs host traversal on hard rays: " << h.summary();

    const std::vector<Ray> shadow = shadowRays(soup, primary, primaryHits, scene.bounds(), 8);
    const Result<std::vector<std::uint8_t>> any = traceAny(bvh.value(), shadow, scheduling);
    ASSERT_TRUE(any.ok()) << any.error().message;
    const std::vector<std::uint8_t> shadowReference = embreeOccluded(*embree.value(), shadow);
    HitComparison s = compareOcclusion(shadowReference, any.value());
    arbitrateOcclusion(s, soup.vertices, shadow, shadowReference, any.value());
    EXPECT_TRUE(s.acceptable()) << "shadow: " << s.summary();
    // Speculation reorders the leaves a lane tests, never the answer.
    EXPECT_EQ(compareOcclusion(traceAnyOnHost(bvh.value(), shadow), any.value()).mismatches, 0u)
        << "kernel vs host any-hit traversal";
  }
}

TEST(TraceKernels, AgreeWithEmbreeOnARandomSoup) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectKernelsAgree(makeTriangleSoupScene(100000, 21));
}

TEST(TraceKernels, ClosedMeshIsWatertight) {
  SKIP_WITHOUT_CUDA_DEVICE();
  // As GpuBvh.ClosedMeshIsWatertight: radial rays through edges and vertices
  // of a star-shaped closed mesh must all cross it, near t = 2.
  const Scene scene = makeBumpySphereScene(100000);
  const TriangleSoup soup = flattenScene(scene);
  const Result<GpuBvh> bvh = buildGpuBvh(soup.vertices);
  ASSERT_TRUE(bvh.ok());
  Pcg32 rng(13, 3);
  std::vector<Ray> rays;
  for (int i = 0; i < 100000; ++i) {
    const std::size_t t = rng.nextU32() % soup.size();
    const Vec3 a = soup.vertices[3 * t + rng.nextU32() % 3];
    const Vec3 b = soup.vertices[3 * t + (rng.nextU32() % 3)];
    const Vec3 p = i % 4 == 0 ? a : a + rng.nextFloat() * (b - a);
    rays.push_back({3.0f * p, 0.0f, -p, kInfinity});
  }
  const Result<std::vector<GpuHit>> hits = traceClosest(bvh.value(), rays);
  ASSERT_TRUE(hits.ok()) << hits.error().message;
  std::size_t leaks = 0;
  for (const GpuHit& h : hits.value()) leaks += h.triangle == GpuHit::kNoHit || std::fabs(h.t - 2.0f) > 2e-3f;
  EXPECT_EQ(leaks, 0u);
}

TEST(TraceKernels, AgreeWithEmbreeOnAClosedMesh) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectKernelsAgree(makeBumpySphereScene(100000));
}

}  // namespace
}  // namespace penumbra::cuda
