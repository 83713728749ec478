// The raycast form factors with the GPU traversal against the CPU raycast
// method (Embree visibility): the same samples, seeds and rays, so within
// 1e-6 absolute, except where a ray passes within float rounding of an edge
// and the two tracers round it differently; such entries must lie within the
// bounds exact visibility gives (validation/form_factor_agreement.h). The host
// variant runs the kernels' traversal code on the CPU.
#include "radiosity/gpu_form_factors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "gpu_test_support.h"
#include "radiosity/embree_visibility.h"
#include "validation/form_factor_agreement.h"

namespace penumbra {
namespace {

using test::cornellBox;

FormFactorMatrix cpuRaycast(const Scene& scene, const RadiosityMesh& mesh, FormFactorOptions options,
                            FormFactorCounters& counters) {
  Result<std::unique_ptr<EmbreeVisibility>> visibility = EmbreeVisibility::build(scene);
  EXPECT_TRUE(visibility.ok());
  options.visibility = visibility.value().get();
  const std::unique_ptr<FormFactorMethod> method = makeRaycastFormFactors(mesh, options);
  return computeFormFactorMatrix(*method, mesh.size(), counters);
}

void expectMatchesCpuRaycast(const Scene& scene, double maxElementArea, int samples, const GpuOptions& gpu) {
  Diagnostics diagnostics;
  const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits{maxElementArea, 0.0}, diagnostics);
  ASSERT_GT(mesh.size(), 10u);
  FormFactorOptions options;
  options.raycastSamples = samples;
  options.seed = 7;
  FormFactorCounters cpuCounters, gpuCounters;
  const FormFactorMatrix cpu = cpuRaycast(scene, mesh, options, cpuCounters);
  GpuFormFactorFigures figures;
  Result<FormFactorMatrix> gpuF = computeRaycastFormFactorsOnGpu(scene, mesh, options, gpu, gpuCounters, &figures);
  ASSERT_TRUE(gpuF.ok()) << gpuF.error().message;
  const FormFactorAgreement d = compareRaycastFormFactors(scene, mesh, options, cpu, gpuF.value(), 1e-6);
  std::printf("  %zu elements, %llu rays (%llu batches): %zu of %zu entries differ by more than 1e-6 (largest %.3g), "
              "%zu explained by rays at edges (%zu where Embree's answer is outside exact visibility's bounds), "
              "%zu unexplained; trace %.3f s\n",
              mesh.size(), static_cast<unsigned long long>(figures.rays),
              static_cast<unsigned long long>(figures.batches), d.differing, d.entries, d.largestDifference,
              d.explained, d.referenceOutside, d.unexplained, figures.traceSeconds);
  EXPECT_EQ(d.unexplained, 0u) << "largest unexplained difference " << d.largestUnexplained;
  // Rounding at edges is rare: a handful of entries in millions.
  EXPECT_LE(d.differing, d.entries / 100000 + 2);
  EXPECT_EQ(gpuCounters.rays, cpuCounters.rays);
}

TEST(GpuFormFactors, HostTraversalMatchesCpuRaycastOnCornellBox) {
  GpuOptions gpu;
  gpu.traceOnHost = true;
  gpu.raysPerBatch = 50000;  // several batches, so the batching is exercised
  expectMatchesCpuRaycast(cornellBox(), 10000.0, 4, gpu);
}

TEST(GpuFormFactors, HostTraversalMatchesCpuRaycastOnAFineCornellMesh) {
  // 2134 elements, 46 M rays: the size at which rays through the blocks'
  // edges first made the two tracers differ.
  GpuOptions gpu;
  gpu.traceOnHost = true;
  expectMatchesCpuRaycast(cornellBox(), 1000.0, 16, gpu);
}

/// Two unit squares facing each other at distance 1, and optionally a large
/// quad half way between them.
Scene facingSquares(bool blocked) {
  Scene scene;
  Material white;
  white.diffuse = Rgb(0.5f);
  const MaterialId m = scene.addMaterial("white", white);
  scene.polygons.push_back({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, m, "bottom"});
  scene.polygons.push_back({{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}, m, "top"});
  if (blocked) scene.polygons.push_back({{{-1, -1, 0.5f}, {2, -1, 0.5f}, {2, 2, 0.5f}, {-1, 2, 0.5f}}, m, "blocker"});
  return scene;
}

TEST(GpuFormFactors, ParallelSquaresClosedFormAndFullBlocker) {
  for (bool blocked : {false, true}) {
    const Scene scene = facingSquares(blocked);
    Diagnostics diagnostics;
    const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits{}, diagnostics);
    ASSERT_EQ(mesh.size(), blocked ? 3u : 2u);
    FormFactorOptions options;
    options.raycastSamples = 1024;
    GpuOptions gpu;
    gpu.traceOnHost = true;
    FormFactorCounters counters;
    Result<FormFactorMatrix> f = computeRaycastFormFactorsOnGpu(scene, mesh, options, gpu, counters);
    ASSERT_TRUE(f.ok()) << f.error().message;
    // Parallel unit squares one apart: F = 0.19982 (Hottel's closed form).
    const double expected = blocked ? 0.0 : 0.19982;
    EXPECT_NEAR(f.value()(0, 1), expected, blocked ? 0.0 : 0.01) << (blocked ? "blocked" : "open");
    EXPECT_NEAR(f.value()(1, 0), expected, blocked ? 0.0 : 0.01);
  }
}

TEST(GpuFormFactors, AnalyticShapesAreRefused) {
  Scene scene = facingSquares(false);
  ShapeInstance sphere{};
  scene.shapes.push_back(sphere);
  Diagnostics diagnostics;
  const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits{}, diagnostics);
  GpuOptions gpu;
  gpu.traceOnHost = true;
  FormFactorCounters counters;
  EXPECT_FALSE(computeRaycastFormFactorsOnGpu(scene, mesh, FormFactorOptions{}, gpu, counters).ok());
}

TEST(GpuFormFactors, NoDeviceIsAnError) {
  if (cuda::deviceCount() > 0) GTEST_SKIP() << "a device is present: " << cuda::deviceDescription(0);
  const Scene scene = facingSquares(false);
  Diagnostics diagnostics;
  const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits{}, diagnostics);
  FormFactorCounters counters;
  EXPECT_FALSE(computeRaycastFormFactorsOnGpu(scene, mesh, FormFactorOptions{}, GpuOptions{}, counters).ok());
}

TEST(GpuFormFactors, DeviceTraversalMatchesCpuRaycastOnCornellBox) {
  SKIP_WITHOUT_CUDA_DEVICE();
  GpuOptions gpu;
  gpu.gpus = 1;
  expectMatchesCpuRaycast(cornellBox(), 2500.0, 16, gpu);  // the scene's own meshing
}

TEST(GpuFormFactors, RowsSplitOverTwoVirtualGpusMatchCpuRaycast) {
  SKIP_WITHOUT_CUDA_DEVICE();
  GpuOptions gpu;
  gpu.gpus = 2;
  gpu.forceVirtualGpus = 2;
  gpu.raysPerBatch = 1 << 20;
  expectMatchesCpuRaycast(cornellBox(), 10000.0, 8, gpu);
}

}  // namespace
}  // namespace penumbra
