#include "radiosity_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bench_table.h"
#include "cuda/device.h"
#include "cuda/jacobi.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "radiosity/embree_visibility.h"
#include "radiosity/form_factors.h"
#include "radiosity/gpu_form_factors.h"
#include "validation/form_factor_agreement.h"
#include "validation/jacobi_reference.h"

namespace penumbra::cuda::bench {

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void formFactorRow(const Scene& scene, double maxElementArea, int samples) {
  Diagnostics diagnostics;
  const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits{maxElementArea, 0.0}, diagnostics);
  FormFactorOptions options;
  options.raycastSamples = samples;
  options.seed = 7;
  Result<std::unique_ptr<EmbreeVisibility>> visibility = EmbreeVisibility::build(scene);
  if (!visibility) return fail(visibility.error().message);
  options.visibility = visibility.value().get();
  const std::unique_ptr<FormFactorMethod> method = makeRaycastFormFactors(mesh, options);
  FormFactorCounters cpuCounters, gpuCounters;
  auto start = std::chrono::steady_clock::now();
  const FormFactorMatrix cpu = computeFormFactorMatrix(*method, mesh.size(), cpuCounters);
  const double cpuSeconds = seconds(start);
  GpuOptions gpu;
  gpu.gpus = 1;
  GpuFormFactorFigures figures;
  start = std::chrono::steady_clock::now();
  Result<FormFactorMatrix> gpuF = computeRaycastFormFactorsOnGpu(scene, mesh, options, gpu, gpuCounters, &figures);
  const double gpuSeconds = seconds(start);
  if (!gpuF) return fail(gpuF.error().message);
  const FormFactorAgreement d = compareRaycastFormFactors(scene, mesh, options, cpu, gpuF.value(), 1e-6);
  const bool ok = d.acceptable() && cpuCounters.rays == gpuCounters.rays;
  allPassed = allPassed && ok;
  const double rays = double(cpuCounters.rays);
  row("raycast F  cornell n=%-5zu s=%-2d %10.0f rays | CPU(Embree) %7.1f Mr/s | GPU end-to-end %7.1f Mr/s %5.1fx, "
      "kernel %8.1f Mr/s | %zu of %zu off by > 1e-6 (max %.2e): %zu explained by rays at edges (Embree outside "
      "exact bounds on %zu), %zu unexplained %s",
      mesh.size(), samples, rays, rays / cpuSeconds * 1e-6, rays / gpuSeconds * 1e-6, cpuSeconds / gpuSeconds,
      figures.traceSeconds > 0 ? double(figures.rays) / figures.traceSeconds * 1e-6 : 0.0, d.differing, d.entries,
      d.largestDifference, d.explained, d.referenceOutside, d.unexplained, ok ? "ok" : "FAIL");
}

/// 1 GPU against `gpus` (virtual: all device 0) on a float system, 30 iterations.
void splitRow(const RandomSystem& system, int gpus, bool virtualGpus) {
  const std::size_t n = system.n;
  JacobiOptions options;
  options.tolerance = 0.0;
  options.maxIterations = 30;
  options.residualEvery = 10;
  const Result<JacobiResult> one = solveJacobiOnDevice(system.f.data(), n, system.rho.data(), system.emission.data(), options);
  options.gpus = gpus;
  if (virtualGpus) options.forceVirtualGpus = gpus;
  const Result<JacobiResult> split =
      solveJacobiOnDevice(system.f.data(), n, system.rho.data(), system.emission.data(), options);
  if (!one) return fail(one.error().message);
  if (!split) return fail(split.error().message);
  std::size_t identical = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < one->radiosity.size(); ++i) {
    const double a = one->radiosity[i], b = split->radiosity[i];
    identical += a == b ? 1 : 0;
    worst = std::max(worst, std::fabs(a - b) / std::max(1e-30, std::fabs(a)));
  }
  const bool ok = worst <= 1e-6;
  allPassed = allPassed && ok;
  const double speedUp = split->msPerIteration > 0 ? one->msPerIteration / split->msPerIteration : 0.0;
  row("jacobi split n=%-6zu %d %-7s GPUs | 1 GPU %8.3f ms/it, split %8.3f ms/it, speed-up %5.2f, efficiency %4.2f | "
      "B identical %zu/%zu, max rel diff %.1e %s | %s",
      n, gpus, virtualGpus ? "virtual" : "real", one->msPerIteration, split->msPerIteration, speedUp,
      virtualGpus ? 0.0 : speedUp / gpus, identical, one->radiosity.size(), worst, ok ? "ok" : "FAIL",
      split->exchange.c_str());
}

}  // namespace

void formFactorRows(const std::string& sourceDir) {
  Diagnostics diagnostics;
  Result<Scene> cornell = loadScene(sourceDir + "/scenes/cornell-box.json", diagnostics);
  if (!cornell) return fail(cornell.error().message);
  formFactorRow(cornell.value(), 2500.0, 16);
  formFactorRow(cornell.value(), 1000.0, 16);
}

void multiGpuJacobiRows() {
  splitRow(makeRandomSystem(8192, 77), 2, true);
  splitRow(makeRandomSystem(8191, 78), 3, true);
  const int visible = deviceCount();
  if (visible >= 2) {
    const RandomSystem large = makeRandomSystem(32768, 79);
    for (int gpus = 2; gpus <= visible; gpus *= 2) splitRow(large, gpus, false);
  }
  if (visible < 2) row("jacobi split over real GPUs: not run (%d device visible)", visible);
}

}  // namespace penumbra::cuda::bench
