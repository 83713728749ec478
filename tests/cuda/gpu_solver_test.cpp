// radiosity/gpu_solver: the device Jacobi through the radiosity API on the
// Cornell box meshed by the radiosity mesher, against the double CPU Jacobi.
#include "radiosity/gpu_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "gpu_test_support.h"
#include "radiosity/pipeline.h"

namespace penumbra {
namespace {

using test::cornellBox;

double relativeL2(const std::vector<DVec3>& a, const std::vector<DVec3>& b) {
  double difference = 0.0, size = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const DVec3 d = a[i] - b[i];
    difference += glm::dot(d, d);
    size += glm::dot(b[i], b[i]);
  }
  return std::sqrt(difference / size);
}

TEST(GpuSolver, PrecisionNames) {
  EXPECT_EQ(parseMatrixPrecision("float"), cuda::MatrixPrecision::Float);
  EXPECT_EQ(parseMatrixPrecision("half"), cuda::MatrixPrecision::Half);
  EXPECT_EQ(parseMatrixPrecision("bf16"), cuda::MatrixPrecision::BFloat16);
  EXPECT_FALSE(parseMatrixPrecision("double").has_value());
}

TEST(GpuSolver, OnlyJacobiRunsOnTheDevice) {
  const Status s = checkGpuSolve(SolverKind::GaussSeidel, GpuOptions{});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("jacobi"), std::string::npos) << s.message();
}

TEST(GpuSolver, NoDeviceIsOneClearError) {
  if (cuda::deviceCount() > 0) GTEST_SKIP() << "a device is present: " << cuda::deviceDescription(0);
  RadiosityOptions options;
  options.device = "cuda";
  options.settings.maxElementArea = 40000;
  Diagnostics diagnostics;
  const Result<RadiosityResult> r = solveRadiosity(cornellBox(), options, diagnostics);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("--device cuda"), std::string::npos) << r.error().message;
}

/// F of the Cornell box at the scene's own meshing, by the scene's method, and
/// the double CPU Jacobi's solution to a tolerance far below float's.
struct CornellSystem {
  RadiosityResult result;
  Solution reference;
};

const CornellSystem& cornellSystem() {
  static const CornellSystem system = [] {
    CornellSystem s;
    const Scene scene = cornellBox();
    RadiosityOptions options;
    options.settings = scene.radiosity;
    options.settings.tolerance = 1e-12;
    options.settings.maxIterations = 5000;
    options.keepMatrix = true;
    Diagnostics diagnostics;
    Result<RadiosityResult> r = solveRadiosity(scene, options, diagnostics);
    EXPECT_TRUE(r.ok()) << r.error().message;
    s.result = std::move(r.value());
    s.reference = s.result.solution;
    return s;
  }();
  return system;
}

TEST(GpuSolver, FloatMatchesDoubleJacobiOnCornellBox) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const CornellSystem& c = cornellSystem();
  ASSERT_TRUE(c.reference.converged);
  SolveOptions options;
  options.tolerance = 1e-7;
  options.maxIterations = 2000;
  GpuOptions gpu;
  gpu.gpus = 1;
  gpu.residualEvery = 1;
  const Result<Solution> solved = solveJacobiOnGpu(c.result.system, *c.result.formFactors, options, gpu);
  ASSERT_TRUE(solved.ok()) << solved.error().message;
  const double error = relativeL2(solved->radiosity, c.reference.radiosity);
  std::printf("  Cornell box, %zu elements, float storage: relative L2 error %.3e after %d iterations\n",
              c.result.mesh.size(), error, solved->iterations);
  EXPECT_LT(error, 1e-5);

  // The same convergence history as the double CPU Jacobi, iteration by
  // iteration, while the residual is far above float's rounding.
  SolveOptions cpuOptions = options;
  const Result<Solution> cpu = solveJacobi(c.result.system, *c.result.formFactors, cpuOptions);
  ASSERT_TRUE(cpu.ok());
  ASSERT_EQ(solved->reports.size(), std::size_t(solved->iterations + 1));  // every iteration reported (k = 1)
  for (std::size_t k = 0; k < solved->reports.size() && k < cpu->reports.size(); ++k) {
    EXPECT_EQ(solved->reports[k].iteration, cpu->reports[k].iteration);
    if (cpu->reports[k].residual < 1e-4) break;
    EXPECT_NEAR(solved->reports[k].residual, cpu->reports[k].residual, 1e-2 * cpu->reports[k].residual) << k;
  }
}

TEST(GpuSolver, HalfAndBfloat16ErrorsOnCornellBox) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const CornellSystem& c = cornellSystem();
  for (cuda::MatrixPrecision p : {cuda::MatrixPrecision::Half, cuda::MatrixPrecision::BFloat16}) {
    SolveOptions options;
    options.tolerance = 1e-6;
    GpuOptions gpu;
    gpu.gpus = 1;
    gpu.precision = p;
    const Result<Solution> solved = solveJacobiOnGpu(c.result.system, *c.result.formFactors, options, gpu);
    ASSERT_TRUE(solved.ok()) << solved.error().message;
    const double error = relativeL2(solved->radiosity, c.reference.radiosity);
    std::printf("  Cornell box, %s storage: relative L2 error %.3e\n", cuda::matrixPrecisionName(p), error);
    // F rounded to 11 (half) or 8 (bf16) significant bits.
    EXPECT_LT(error, p == cuda::MatrixPrecision::Half ? 1e-3 : 8e-3);
  }
}

TEST(GpuSolver, TwoVirtualGpusGiveTheOneGpuSolution) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const CornellSystem& c = cornellSystem();
  SolveOptions options;
  options.tolerance = 1e-6;
  GpuOptions gpu;
  gpu.gpus = 1;
  const Result<Solution> one = solveJacobiOnGpu(c.result.system, *c.result.formFactors, options, gpu);
  gpu.gpus = 2;
  gpu.forceVirtualGpus = 2;
  Stats stats;
  const Result<Solution> two = solveJacobiOnGpu(c.result.system, *c.result.formFactors, options, gpu, &stats);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(stats.number("gpu.count"), 2.0);
  ASSERT_EQ(one->radiosity.size(), two->radiosity.size());
  for (std::size_t i = 0; i < one->radiosity.size(); ++i)
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(two->radiosity[i][ch], one->radiosity[i][ch], 1e-6 * std::fabs(one->radiosity[i][ch])) << i;
}

TEST(GpuSolver, PipelineOnTheDeviceReportsEveryKthIteration) {
  SKIP_WITHOUT_CUDA_DEVICE();
  RadiosityOptions options;
  const Scene scene = cornellBox();
  options.settings = scene.radiosity;
  options.settings.maxElementArea = 10000;
  options.settings.formFactors = FormFactorKind::Raycast;
  options.settings.tolerance = 1e-6;
  options.device = "cuda";
  options.gpu.residualEvery = 3;
  Diagnostics diagnostics;
  const Result<RadiosityResult> r = solveRadiosity(scene, options, diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_FALSE(r->solution.reports.empty());
  for (std::size_t k = 0; k + 1 < r->solution.reports.size(); ++k)
    EXPECT_EQ(r->solution.reports[k].iteration, int(3 * k));
  EXPECT_TRUE(r->solution.converged);
  const Stats::Value* device = r->stats.find("device");
  ASSERT_NE(device, nullptr);
  EXPECT_EQ(std::get<std::string>(*device), "cuda");
}

}  // namespace
}  // namespace penumbra
