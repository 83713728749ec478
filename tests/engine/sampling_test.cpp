#include "engine/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "engine/rng.h"

namespace penumbra {
namespace {

// ---- Random numbers -----------------------------------------------------------------------------

TEST(Pcg32, ReferenceOutputsOfThePcgDemo) {
  // pcg32-global-demo / pcg32_srandom_r(&rng, 42u, 54u).
  Pcg32 rng(42u, 54u);
  const std::uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected) EXPECT_EQ(rng.nextU32(), e);
}

TEST(Pcg32, FloatsAreInTheHalfOpenUnitInterval) {
  Pcg32 rng(7u, 3u);
  double sum = 0.0;
  float largest = 0.0f;
  constexpr int n = 1 << 20;
  for (int i = 0; i < n; ++i) {
    const float u = rng.nextFloat();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    largest = glm::max(largest, u);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 1e-3);
  EXPECT_GT(largest, 0.999f);
  // The largest possible output maps strictly below 1.
  EXPECT_LT(static_cast<float>(0xffffffffu >> 8) * 0x1p-24f, 1.0f);
}

TEST(Pcg32, AdvanceSkipsAhead) {
  Pcg32 stepped(1u, 2u), jumped(1u, 2u);
  for (int i = 0; i < 1000; ++i) stepped.nextU32();
  jumped.advance(1000);
  EXPECT_EQ(stepped.nextU32(), jumped.nextU32());
}

TEST(Mix64, SplitMix64Reference) {
  // splitmix64 seeded with 0 returns mix64(0x9e3779b97f4a7c15) first.
  EXPECT_EQ(mix64(0x9e3779b97f4a7c15ULL), 0xe220a8397b1dcdafULL);
  EXPECT_NE(mix64(1), mix64(2));
}

TEST(PixelSampleRng, DependsOnlyOnSeedPixelAndSample) {
  auto firstFour = [](Pcg32 r) {
    std::uint64_t a = r.nextU32(), b = r.nextU32();
    return (a << 32) ^ b ^ (std::uint64_t(r.nextU32()) << 16) ^ r.nextU32();
  };
  const std::uint64_t reference = firstFour(pixelSampleRng(9, 1234, 5));
  // Whatever was drawn elsewhere in between, the same key gives the same stream.
  Pcg32 unrelated(3, 3);
  for (int i = 0; i < 100; ++i) unrelated.nextU32();
  EXPECT_EQ(firstFour(pixelSampleRng(9, 1234, 5)), reference);
  EXPECT_NE(firstFour(pixelSampleRng(10, 1234, 5)), reference);
  EXPECT_NE(firstFour(pixelSampleRng(9, 1235, 5)), reference);
  EXPECT_NE(firstFour(pixelSampleRng(9, 1234, 6)), reference);
  // Neighbouring pixels and samples do not share first outputs.
  std::set<std::uint32_t> firsts;
  for (std::uint32_t p = 0; p < 64; ++p)
    for (std::uint32_t s = 0; s < 64; ++s) firsts.insert(pixelSampleRng(1, p, s).nextU32());
  EXPECT_GT(firsts.size(), 4090u);
}

// ---- Stratification -----------------------------------------------------------------------------

TEST(StratifiedSample2D, EachStratumOnceForASquareCount) {
  Pcg32 rng(1, 1);
  std::set<int> cells;
  for (std::uint32_t i = 0; i < 16; ++i) {
    const Vec2 s = stratifiedSample2D(i, 16, Vec2(rng.nextFloat(), rng.nextFloat()));
    ASSERT_GE(s.x, 0.0f);
    ASSERT_LT(s.x, 1.0f);
    ASSERT_LT(s.y, 1.0f);
    const int cx = static_cast<int>(s.x * 4), cy = static_cast<int>(s.y * 4);
    EXPECT_EQ(cx, static_cast<int>(i % 4));
    EXPECT_EQ(cy, static_cast<int>(i / 4));
    cells.insert(cy * 4 + cx);
  }
  EXPECT_EQ(cells.size(), 16u);
  // Jitter at the top of its range stays inside the unit square.
  const Vec2 edge = stratifiedSample2D(15, 16, Vec2(0x1.fffffep-1f));
  EXPECT_LT(edge.x, 1.0f);
  EXPECT_LT(edge.y, 1.0f);
}

TEST(StratifiedSample2D, NonSquareCountStratifiesTheLargestSquare) {
  // 10 samples: a 3 x 3 grid, one each, and the tenth uniform (its jitter as is).
  std::set<int> cells;
  for (std::uint32_t i = 0; i < 9; ++i) {
    const Vec2 s = stratifiedSample2D(i, 10, Vec2(0.5f));
    cells.insert(static_cast<int>(s.y * 3) * 3 + static_cast<int>(s.x * 3));
  }
  EXPECT_EQ(cells.size(), 9u);
  EXPECT_EQ(stratifiedSample2D(9, 10, Vec2(0.3f, 0.7f)), Vec2(0.3f, 0.7f));
  EXPECT_EQ(stratifiedSample2D(0, 1, Vec2(0.3f, 0.7f)), Vec2(0.3f, 0.7f));
}

constexpr double kPiD = 3.14159265358979323846;

// ---- Warps --------------------------------------------------------------------------------------

TEST(SampleUniformDiskConcentric, KnownPointsAndRange) {
  EXPECT_EQ(sampleUniformDiskConcentric(Vec2(0.5f)), Vec2(0.0f));
  const Vec2 right = sampleUniformDiskConcentric(Vec2(1.0f, 0.5f));
  EXPECT_NEAR(right.x, 1.0f, 1e-6f);
  EXPECT_NEAR(right.y, 0.0f, 1e-6f);
  const Vec2 up = sampleUniformDiskConcentric(Vec2(0.5f, 1.0f));
  EXPECT_NEAR(up.x, 0.0f, 1e-6f);
  EXPECT_NEAR(up.y, 1.0f, 1e-6f);
  Pcg32 rng(4, 4);
  int inHalfRadius = 0;
  for (int i = 0; i < 100000; ++i) {
    const Vec2 d = sampleUniformDiskConcentric(Vec2(rng.nextFloat(), rng.nextFloat()));
    ASSERT_LE(glm::length(d), 1.0f + 1e-6f);
    inHalfRadius += glm::length(d) < 0.5f;
  }
  EXPECT_NEAR(inHalfRadius / 100000.0, 0.25, 0.005);  // area fraction of the inner disk
}

/// Pearson's chi-square of directions binned in (z, phi) against the
/// probability `binMass(z0, z1, phi0, phi1)`; returns true when the
/// statistic is below the 1e-4 upper quantile (Wilson-Hilferty).
bool chiSquarePasses(const std::function<Vec3(Vec2)>& sampler,
                     const std::function<double(double, double, double, double)>& binMass, double zMin, int n) {
  constexpr int zBins = 10, phiBins = 20;
  std::vector<double> observed(zBins * phiBins, 0.0);
  Pcg32 rng(77, 5);
  for (int i = 0; i < n; ++i) {
    const Vec3 w = sampler(Vec2(rng.nextFloat(), rng.nextFloat()));
    double phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * kPiD;
    const int zi = glm::clamp(static_cast<int>((w.z - zMin) / (1.0 - zMin) * zBins), 0, zBins - 1);
    const int pi = glm::clamp(static_cast<int>(phi / (2 * kPiD) * phiBins), 0, phiBins - 1);
    observed[zi * phiBins + pi] += 1.0;
  }
  double chi2 = 0.0;
  for (int zi = 0; zi < zBins; ++zi)
    for (int pi = 0; pi < phiBins; ++pi) {
      const double z0 = zMin + (1.0 - zMin) * zi / zBins, z1 = zMin + (1.0 - zMin) * (zi + 1) / zBins;
      const double p0 = 2 * kPiD * pi / phiBins, p1 = 2 * kPiD * (pi + 1) / phiBins;
      const double expected = n * binMass(z0, z1, p0, p1);
      chi2 += (observed[zi * phiBins + pi] - expected) * (observed[zi * phiBins + pi] - expected) / expected;
    }
  const double dof = zBins * phiBins - 1, z = 3.719;  // the standard normal's 1 - 1e-4 quantile
  const double critical = dof * std::pow(1.0 - 2.0 / (9.0 * dof) + z * std::sqrt(2.0 / (9.0 * dof)), 3.0);
  return chi2 < critical;
}

// Densities integrated over a bin: dw = dz dphi, so the mass is the pdf's integral over z times dphi.
double cosineMass(double z0, double z1, double p0, double p1) { return (z1 * z1 - z0 * z0) / 2.0 * (p1 - p0) / kPiD; }
double sphereMass(double z0, double z1, double p0, double p1) { return (z1 - z0) * (p1 - p0) / (4.0 * kPiD); }

TEST(SampleCosineHemisphere, ChiSquareAgainstCosineDensity) {
  EXPECT_TRUE(chiSquarePasses(sampleCosineHemisphere, cosineMass, 0.0, 1000000));
  // The test has teeth: uniform hemisphere directions fail it.
  const auto uniformHemisphere = [](Vec2 u) { Vec3 w = sampleUniformSphere(u); w.z = std::fabs(w.z); return w; };
  EXPECT_FALSE(chiSquarePasses(uniformHemisphere, cosineMass, 0.0, 1000000));
  EXPECT_FLOAT_EQ(cosineHemispherePdf(1.0f), kInvPi);
  EXPECT_FLOAT_EQ(cosineHemispherePdf(-0.5f), 0.0f);
}

TEST(SampleUniformSphere, ChiSquareAgainstUniformDensity) {
  EXPECT_TRUE(chiSquarePasses(sampleUniformSphere, sphereMass, -1.0, 1000000));
  EXPECT_FALSE(chiSquarePasses(sampleCosineHemisphere, sphereMass, -1.0, 1000000));
  EXPECT_FLOAT_EQ(uniformSpherePdf(), 1.0f / (4.0f * kPi));
}

TEST(SampleUniformCone, ChiSquareInsideTheCone) {
  const double cosMax = 0.8;
  const auto cone = [](Vec2 u) { return sampleUniformCone(u, 0.8f); };
  const auto mass = [&](double z0, double z1, double p0, double p1) {
    return (z1 - z0) * (p1 - p0) / (2.0 * kPiD * (1.0 - cosMax));
  };
  EXPECT_TRUE(chiSquarePasses(cone, mass, cosMax, 500000));
  Pcg32 rng(3, 9);
  for (int i = 0; i < 10000; ++i) ASSERT_GE(sampleUniformCone(Vec2(rng.nextFloat(), rng.nextFloat()), 0.8f).z, 0.8f - 1e-6f);
  // The cone's solid angle is 2 pi (1 - cos): 0.4 pi here.
  EXPECT_NEAR(uniformConePdf(0.8f), 1.0 / (0.4 * kPiD), 1e-4);
}

TEST(SampleUniformTriangle, BarycentricsAreUniform) {
  Pcg32 rng(6, 6);
  double sum0 = 0, sum1 = 0, sumSq0 = 0;
  int nearVertex0 = 0;
  constexpr int n = 400000;
  for (int i = 0; i < n; ++i) {
    const Vec3 b = sampleUniformTriangle(Vec2(rng.nextFloat(), rng.nextFloat()));
    ASSERT_GE(b.x, 0.0f);
    ASSERT_GE(b.y, 0.0f);
    ASSERT_GE(b.z, -1e-6f);
    ASSERT_NEAR(b.x + b.y + b.z, 1.0f, 1e-6f);
    sum0 += b.x;
    sum1 += b.y;
    sumSq0 += double(b.x) * b.x;
    nearVertex0 += b.x > 0.5f;
  }
  // Uniform barycentrics are Dirichlet(1,1,1): mean 1/3, E[b^2] = 1/6, P(b0 > 1/2) = 1/4.
  EXPECT_NEAR(sum0 / n, 1.0 / 3.0, 2e-3);
  EXPECT_NEAR(sum1 / n, 1.0 / 3.0, 2e-3);
  EXPECT_NEAR(sumSq0 / n, 1.0 / 6.0, 2e-3);
  EXPECT_NEAR(double(nearVertex0) / n, 0.25, 3e-3);
}

TEST(PowerHeuristic, Weights) {
  EXPECT_FLOAT_EQ(powerHeuristic(1, 1.0f, 1, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(powerHeuristic(1, 2.0f, 1, 1.0f), 0.8f);
  EXPECT_FLOAT_EQ(powerHeuristic(1, 1.0f, 1, 2.0f), 0.2f);
  EXPECT_FLOAT_EQ(powerHeuristic(2, 1.0f, 1, 1.0f), 0.8f);  // counts weigh like pdfs
  EXPECT_FLOAT_EQ(powerHeuristic(1, kInfinity, 1, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(powerHeuristic(1, 0.0f, 1, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(powerHeuristic(1, 0.0f, 1, 3.0f), 0.0f);
}

// ---- Discrete distribution ----------------------------------------------------------------------

TEST(Distribution1D, CdfAndSampling) {
  const std::vector<float> weights = {1.0f, 0.0f, 3.0f};
  const std::vector<float> cdf = buildCdf(weights);
  ASSERT_EQ(cdf.size(), 4u);
  EXPECT_FLOAT_EQ(cdf[0], 0.0f);
  EXPECT_FLOAT_EQ(cdf[1], 0.25f);
  EXPECT_FLOAT_EQ(cdf[2], 0.25f);
  EXPECT_FLOAT_EQ(cdf[3], 1.0f);
  const Distribution1DView d{cdf.data(), 3, cdfTotal(weights)};
  EXPECT_FLOAT_EQ(d.total, 4.0f);
  float pdf = 0.0f;
  EXPECT_EQ(d.sample(0.1f, pdf), 0);
  EXPECT_FLOAT_EQ(pdf, 0.25f);
  EXPECT_EQ(d.sample(0.25f, pdf), 2);  // the empty item 1 is never chosen
  EXPECT_FLOAT_EQ(pdf, 0.75f);
  EXPECT_EQ(d.sample(0x1.fffffep-1f, pdf), 2);
  EXPECT_EQ(d.sample(1.0f, pdf), 2);  // clamped
  EXPECT_EQ(d.sample(0.0f, pdf), 0);
  EXPECT_FLOAT_EQ(d.probability(1), 0.0f);
}

TEST(Distribution1D, LeadingZerosAllZerosAndFrequencies) {
  const std::vector<float> leading = buildCdf({0.0f, 0.0f, 2.0f});
  float pdf = 0.0f;
  EXPECT_EQ((Distribution1DView{leading.data(), 3, 2.0f}.sample(0.0f, pdf)), 2);
  EXPECT_FLOAT_EQ(pdf, 1.0f);
  const std::vector<float> none = buildCdf({0.0f, 0.0f, 0.0f, 0.0f});
  EXPECT_FLOAT_EQ(none[2], 0.5f);  // uniform
  EXPECT_EQ(cdfTotal({0.0f, -1.0f, std::nanf("")}), 0.0f);

  const std::vector<float> weights = {5.0f, 1.0f, 0.0f, 2.0f, 8.0f};
  const std::vector<float> cdf = buildCdf(weights);
  const Distribution1DView d{cdf.data(), 5, cdfTotal(weights)};
  std::vector<int> counts(5, 0);
  Pcg32 rng(8, 8);
  constexpr int n = 160000;
  for (int i = 0; i < n; ++i) ++counts[d.sample(rng.nextFloat(), pdf)];
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(double(counts[i]) / n, weights[i] / 16.0, 4e-3) << "item " << i;
}

TEST(SampleUniformTriangle, SelectsGiveTheBranchsBits) {
  // The CPU's selects against the branch the GPU runs: the same floats, ties
  // (u.x == u.y) and the ends of [0, 1) included.
  std::vector<Vec2> us = {{0.0f, 0.0f}, {0.5f, 0.5f}, {0.0f, 0x1.fffffep-1f}, {0x1.fffffep-1f, 0.0f}, {0x1p-149f, 0.0f}};
  Pcg32 rng(41, 7);
  for (int i = 0; i < 100000; ++i) us.push_back({rng.nextFloat(), rng.nextFloat()});
  for (const Vec2& u : us) {
    const Vec3 a = sampleUniformTriangle(u), b = sampleUniformTriangleBranching(u);
    ASSERT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << u.x << ", " << u.y;
  }
}

}  // namespace
}  // namespace penumbra
