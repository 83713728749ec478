// The device Jacobi against a double-precision CPU Jacobi on the same inputs.
#include "cuda/jacobi.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "cuda/device.h"
#include "validation/jacobi_reference.h"

namespace penumbra::cuda {
namespace {

#define SKIP_WITHOUT_CUDA_DEVICE()                                                          \
  if (deviceCount() == 0) GTEST_SKIP() << "no CUDA device: " << deviceDescription(0)      \
                                       << "; the device tests run on a machine with a GPU"

TEST(JacobiReference, SolvesATwoElementSystemInClosedForm) {
  // B0 = 1 + 0.5 * 0.5 B1, B1 = 0 + 0.5 * 0.5 B0: B0 = 1 / (1 - 1/16) = 16/15, B1 = 4/15.
  RandomSystem s;
  s.n = 2;
  s.f = {0.0f, 0.5f, 0.5f, 0.0f};
  s.rho = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
  s.emission = {1.0f, 0.0f, 1.0f, 0.0f, 1.0f, 0.0f};
  const ReferenceSolution r = solveJacobiReference(s, 1e-12, 200);
  EXPECT_NEAR(r.radiosity[0], 16.0 / 15.0, 1e-11);
  EXPECT_NEAR(r.radiosity[1], 4.0 / 15.0, 1e-11);
  EXPECT_LT(r.history.back(), 1e-12);
}

TEST(JacobiOnDevice, NoDeviceIsAnErrorNotACrash) {
  if (deviceCount() > 0) GTEST_SKIP() << "a device is present: " << deviceDescription(0);
  const RandomSystem s = makeRandomSystem(8, 1);
  EXPECT_FALSE(solveJacobiOnDevice(s.f.data(), s.n, s.rho.data(), s.emission.data(), {}).ok());
}

void expectMatchesReference(std::size_t n, std::uint64_t seed) {
  const RandomSystem s = makeRandomSystem(n, seed);
  const ReferenceSolution reference = solveJacobiReference(s, 1e-6, 500);
  JacobiOptions options;
  options.tolerance = 1e-6;
  options.maxIterations = 500;
  options.residualEvery = 1;  // the whole history, to compare it
  const Result<JacobiResult> gpu = solveJacobiOnDevice(s.f.data(), n, s.rho.data(), s.emission.data(), options);
  ASSERT_TRUE(gpu.ok()) << gpu.error().message;
  EXPECT_LT(relativeL2(gpu.value().radiosity, reference.radiosity), 1e-5) << "n = " << n;
  // The same convergence history while the residual is far above float's rounding.
  ASSERT_FALSE(gpu.value().history.empty());
  for (std::size_t k = 0; k < gpu.value().history.size() && k < reference.history.size(); ++k) {
    if (reference.history[k] < 1e-4) break;
    EXPECT_NEAR(gpu.value().history[k], reference.history[k], 1e-2 * reference.history[k]) << "iteration " << k;
  }
  EXPECT_NEAR(gpu.value().iterations, reference.iterations, 2);
}

TEST(JacobiOnDevice, MatchesDoubleReferenceAtN1000) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectMatchesReference(1000, 5);
}

TEST(JacobiOnDevice, MatchesDoubleReferenceAtN4096) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectMatchesReference(4096, 6);
}

TEST(JacobiOnDevice, UnpaddedSizeAndResidualEveryK) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const RandomSystem s = makeRandomSystem(777, 7);  // not a multiple of the padding
  const ReferenceSolution reference = solveJacobiReference(s, 0.0, 24);
  JacobiOptions options;
  options.tolerance = 0.0;
  options.maxIterations = 24;
  options.residualEvery = 5;
  const Result<JacobiResult> gpu = solveJacobiOnDevice(s.f.data(), s.n, s.rho.data(), s.emission.data(), options);
  ASSERT_TRUE(gpu.ok()) << gpu.error().message;
  EXPECT_EQ(gpu.value().iterations, 24);
  EXPECT_EQ(gpu.value().historyIterations, (std::vector<int>{0, 5, 10, 15, 20, 24}));
  EXPECT_LT(relativeL2(gpu.value().radiosity, reference.radiosity), 1e-5);
}

TEST(JacobiOnDevice, HalfAndBfloat16StorageStayCloseToTheReference) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const RandomSystem s = makeRandomSystem(2048, 9);
  const ReferenceSolution reference = solveJacobiReference(s, 1e-6, 500);
  for (MatrixPrecision p : {MatrixPrecision::Half, MatrixPrecision::BFloat16}) {
    JacobiOptions options;
    options.tolerance = 1e-6;
    options.maxIterations = 500;
    options.precision = p;
    const Result<JacobiResult> gpu = solveJacobiOnDevice(s.f.data(), s.n, s.rho.data(), s.emission.data(), options);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    const double error = relativeL2(gpu.value().radiosity, reference.radiosity);
    // Rounding F to 11 (half) or 8 (bf16) significant bits: errors near 2^-12 and 2^-9 at worst.
    EXPECT_LT(error, p == MatrixPrecision::Half ? 1e-3 : 8e-3) << matrixPrecisionName(p);
    std::printf("  %s storage: relative L2 error %.3e\n", matrixPrecisionName(p), error);
  }
}

TEST(JacobiOnDevice, MatchesDoubleReferenceAtN16384) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectMatchesReference(16384, 8);
}

TEST(SelectDevices, NoDeviceIsAnError) {
  if (deviceCount() > 0) GTEST_SKIP() << "a device is present: " << deviceDescription(0);
  EXPECT_FALSE(selectDevices(0).ok());
  EXPECT_FALSE(selectDevices(2, 2).ok());  // virtual GPUs need device 0
}

TEST(SelectDevices, VirtualGpusAllMapToDeviceZero) {
  SKIP_WITHOUT_CUDA_DEVICE();
  const Result<std::vector<int>> two = selectDevices(0, 2);
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two.value(), (std::vector<int>{0, 0}));
  const Result<std::vector<int>> one = selectDevices(1, 3);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one.value(), (std::vector<int>{0}));
  EXPECT_FALSE(selectDevices(4, 3).ok());
  EXPECT_FALSE(selectDevices(deviceCount() + 1).ok());
  EXPECT_FALSE(selectDevices(-1).ok());
}

/// The split over `gpus` GPUs against one GPU: the same rows by the same
/// kernel, so B agrees to the last bit (the issue asks 1e-6 relative).
void expectSplitEqualsOneGpu(std::size_t n, int gpus, bool virtualGpus, MatrixPrecision precision) {
  const RandomSystem s = makeRandomSystem(n, 11 + n);
  JacobiOptions options;
  options.tolerance = 1e-6;
  options.maxIterations = 300;
  options.residualEvery = 3;
  options.precision = precision;
  const Result<JacobiResult> one = solveJacobiOnDevice(s.f.data(), n, s.rho.data(), s.emission.data(), options);
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_EQ(one.value().exchange, "none");
  options.gpus = gpus;
  if (virtualGpus) options.forceVirtualGpus = gpus;
  const Result<JacobiResult> split = solveJacobiOnDevice(s.f.data(), n, s.rho.data(), s.emission.data(), options);
  ASSERT_TRUE(split.ok()) << split.error().message;
  ASSERT_EQ(split.value().devices.size(), std::size_t(gpus));
  std::printf("  n=%zu, %d %s GPUs, %s: exchange %s\n", n, gpus, virtualGpus ? "virtual" : "real",
              matrixPrecisionName(precision), split.value().exchange.c_str());
  EXPECT_EQ(split.value().iterations, one.value().iterations);
  const std::vector<float>& a = one.value().radiosity;
  const std::vector<float>& b = split.value().radiosity;
  ASSERT_EQ(a.size(), b.size());
  std::size_t identical = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    identical += a[i] == b[i] ? 1 : 0;
    worst = std::max(worst, std::fabs(double(a[i]) - double(b[i])) / std::max(1e-30, std::fabs(double(a[i]))));
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_EQ(identical, a.size()) << "same arithmetic per row: expected bit-identical B";
}

TEST(JacobiMultiGpu, TwoVirtualGpusOnOneDeviceEqualOneGpu) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectSplitEqualsOneGpu(2000, 2, true, MatrixPrecision::Float);
  expectSplitEqualsOneGpu(777, 2, true, MatrixPrecision::Float);  // blocks not a multiple of the padding
}

TEST(JacobiMultiGpu, UnevenVirtualSplitsAndHalfStorage) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectSplitEqualsOneGpu(1001, 3, true, MatrixPrecision::Float);
  expectSplitEqualsOneGpu(1500, 2, true, MatrixPrecision::Half);
  expectSplitEqualsOneGpu(1500, 4, true, MatrixPrecision::BFloat16);
  expectSplitEqualsOneGpu(10, 4, true, MatrixPrecision::Float);  // a GPU with no rows
}

TEST(JacobiMultiGpu, RealGpusEqualOneGpu) {
  SKIP_WITHOUT_CUDA_DEVICE();
  if (deviceCount() < 2) GTEST_SKIP() << "one CUDA device: the split over real GPUs needs two";
  expectSplitEqualsOneGpu(4096, 2, false, MatrixPrecision::Float);
  expectSplitEqualsOneGpu(4096, deviceCount(), false, MatrixPrecision::Float);
}

TEST(JacobiMultiGpu, PeerCopiesWithoutNcclEqualOneGpu) {
  SKIP_WITHOUT_CUDA_DEVICE();
  if (deviceCount() < 2) GTEST_SKIP() << "one CUDA device: the split over real GPUs needs two";
  const RandomSystem s = makeRandomSystem(3000, 21);
  JacobiOptions options;
  options.tolerance = 1e-6;
  const Result<JacobiResult> one = solveJacobiOnDevice(s.f.data(), s.n, s.rho.data(), s.emission.data(), options);
  options.gpus = 2;
  options.disableNccl = true;
  const Result<JacobiResult> split = solveJacobiOnDevice(s.f.data(), s.n, s.rho.data(), s.emission.data(), options);
  ASSERT_TRUE(one.ok() && split.ok());
  EXPECT_NE(split.value().exchange.find("peer copies"), std::string::npos) << split.value().exchange;
  EXPECT_EQ(split.value().radiosity, one.value().radiosity);
}

}  // namespace
}  // namespace penumbra::cuda
