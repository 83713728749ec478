// The samplers: the Sobol pair is a (0,2)-sequence (checked against the
// definition of its generator matrices, and by counting points in every
// elementary interval), Owen scrambling keeps that and is a pure function of
// its seed, the padding permutation is one, a pixel's Sobol points keep
// their stratification in every dimension, and the PCG samplers draw what
// the stream gives (the GPU's images rest on it).
#include "raytrace/pixel_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace penumbra::test {
namespace {

/// Sobol's second dimension from its definition: the generator matrix is
/// Pascal's triangle mod 2, entry (j, k) being C(k, j) mod 2, which by
/// Lucas's theorem is 1 exactly when the bits of j are a subset of k's.
std::uint32_t sobol1Reference(std::uint32_t index) {
  std::uint32_t x = 0;
  for (int j = 0; j < 32; ++j) {
    int parity = 0;
    for (int k = 0; k < 32; ++k)
      if (((index >> k) & 1u) && (k & j) == j) parity ^= 1;
    if (parity) x |= 1u << (31 - j);
  }
  return x;
}

/// Whether the 2^k points (x, y) fill every elementary interval of area
/// 2^-k (all 2^a x 2^(k-a) grids) exactly once.
bool isNet(const std::vector<std::uint32_t>& xs, const std::vector<std::uint32_t>& ys, int k) {
  for (int a = 0; a <= k; ++a) {
    std::vector<int> count(std::size_t(1) << k, 0);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const std::uint32_t cx = a == 0 ? 0u : xs[i] >> (32 - a);
      const std::uint32_t cy = a == k ? 0u : ys[i] >> (32 - (k - a));
      if (++count[(std::size_t(cx) << (k - a)) | cy] > 1) return false;
    }
  }
  return true;
}

std::uint32_t toFixed(float u) { return std::uint32_t(std::ldexp(double(u), 32)); }

TEST(Sobol, SecondDimensionFollowsItsGeneratorMatrix) {
  for (std::uint32_t i = 0; i < 4096; ++i) ASSERT_EQ(sobolDimension1(i), sobol1Reference(i)) << i;
  for (const std::uint32_t i : {0x12345678u, 0x80000000u, 0xffffffffu})
    EXPECT_EQ(sobolDimension1(i), sobol1Reference(i)) << i;
  // The first points, as fractions.
  const double expected[] = {0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (std::uint32_t i = 0; i < 8; ++i) EXPECT_EQ(std::ldexp(double(sobolDimension1(i)), -32), expected[i]) << i;
  EXPECT_EQ(sobolDimension0(1), 0x80000000u);
  EXPECT_EQ(sobolDimension0(6), 0x60000000u);  // 0.011 in binary: 110 reversed
}

TEST(Sobol, FirstPowerOfTwoPointsAreStratifiedInEveryElementaryInterval) {
  for (int k = 0; k <= 14; ++k) {
    std::vector<std::uint32_t> xs, ys;
    for (std::uint32_t i = 0; i < (1u << k); ++i) {
      xs.push_back(sobolDimension0(i));
      ys.push_back(sobolDimension1(i));
    }
    EXPECT_TRUE(isNet(xs, ys, k)) << "2^" << k << " points";
    // Any aligned block of 2^k consecutive points is a net too (a (0,2)-sequence).
    xs.clear();
    ys.clear();
    for (std::uint32_t i = 5u << k; i < (6u << k); ++i) {
      xs.push_back(sobolDimension0(i));
      ys.push_back(sobolDimension1(i));
    }
    EXPECT_TRUE(isNet(xs, ys, k)) << "block 5 of 2^" << k << " points";
  }
  // The check can fail: the Halton-like pair (bit reversal, bit reversal of i * 3) is no net.
  std::vector<std::uint32_t> xs, ys;
  for (std::uint32_t i = 0; i < 64; ++i) {
    xs.push_back(sobolDimension0(i));
    ys.push_back(sobolDimension0(i * 3u + 1u));
  }
  EXPECT_FALSE(isNet(xs, ys, 6));
}

TEST(Sobol, OwenScramblingKeepsTheNetAndIsAFunctionOfItsSeed) {
  for (const std::uint32_t seed : {0u, 1u, 0xdeadbeefu, 0x7fffffffu}) {
    for (int k = 0; k <= 12; ++k) {
      // Digit by digit all the way, and only as deep as the points need.
      for (const int depth : {24, k + 2, k}) {
        std::vector<std::uint32_t> xs, ys;
        std::set<std::uint32_t> distinct;
        for (std::uint32_t i = 0; i < (1u << k); ++i) {
          xs.push_back(owenScramble(sobolDimension0(i), seed, depth));
          ys.push_back(owenScramble(sobolDimension1(i), seed ^ 0x51ed270bu, depth));
          distinct.insert(xs.back());
        }
        EXPECT_TRUE(isNet(xs, ys, k)) << "seed " << seed << ", 2^" << k << " points, depth " << depth;
        EXPECT_EQ(distinct.size(), xs.size());
      }
    }
  }
  // The same seed gives the same bits; another seed moves the points.
  int moved = 0;
  for (std::uint32_t i = 0; i < 256; ++i) {
    const std::uint32_t v = sobolDimension1(i);
    EXPECT_EQ(owenScramble(v, 42u), owenScramble(v, 42u));
    moved += owenScramble(v, 42u) != owenScramble(v, 43u) ? 1 : 0;
    EXPECT_EQ(owenScramble(v, 42u) & 0xffu, 0u);  // 24 bits: what a float keeps
  }
  EXPECT_GT(moved, 200);
  // The digits below the depth move too (flipped together, not left alone).
  int lowMoved = 0;
  for (std::uint32_t i = 0; i < 256; ++i)
    lowMoved += (owenScramble(sobolDimension0(i), 42u, 8) & 0x00ffff00u) != (sobolDimension0(i) & 0x00ffff00u) ? 1 : 0;
  EXPECT_GT(lowMoved, 200);
  // Nested: values that share their top d digits share them after scrambling
  // as well, and values that differ in digit d still differ there.
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const std::uint32_t a = std::uint32_t(mix64(i)), b = std::uint32_t(mix64(i + 77777));
    const int shared = a == b ? 32 : __builtin_clz(a ^ b);
    const std::uint32_t sa = owenScramble(a, 9u), sb = owenScramble(b, 9u);
    if (shared < 24) {
      EXPECT_EQ(__builtin_clz(sa ^ sb), shared) << a << " " << b;
    }
  }
}

TEST(Sobol, ScrambledPointsAreUniform) {
  // Over many seeds, one fixed point's scrambled value is uniform, even with
  // only 3 digits scrambled one by one: its mean, the share below 1/4 and the
  // share in the finest digits' lower half match within 5 standard errors.
  const int n = 20000;
  double sum = 0.0;
  int below = 0, lowHalf = 0;
  for (int s = 0; s < n; ++s) {
    const float u = fixedToFloat(owenScramble(sobolDimension0(3), std::uint32_t(mix64(std::uint64_t(s))), 3));
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    sum += u;
    below += u < 0.25f ? 1 : 0;
    lowHalf += std::fmod(double(u) * 65536.0, 1.0) < 0.5 ? 1 : 0;
  }
  EXPECT_NEAR(double(lowHalf) / n, 0.5, 5.0 * std::sqrt(0.25 / n));
  EXPECT_NEAR(sum / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(double(below) / n, 0.25, 5.0 * std::sqrt(0.25 * 0.75 / n));
}

TEST(Sobol, PermuteIndexIsAPermutationForAnyCount) {
  for (const std::uint32_t n : {1u, 2u, 3u, 5u, 16u, 17u, 144u, 1000u, 1024u, 4097u}) {
    for (const std::uint64_t seed : {0ULL, 1ULL, 0x0123456789abcdefULL, ~0ULL}) {
      std::set<std::uint32_t> seen;
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t p = permuteIndex(i, n, seed);
        ASSERT_LT(p, n) << n;
        seen.insert(p);
      }
      EXPECT_EQ(seen.size(), n) << "n " << n << " seed " << seed;
    }
  }
  // Seeds give different orders.
  int differ = 0;
  for (std::uint32_t i = 0; i < 64; ++i) differ += permuteIndex(i, 64, 1) != permuteIndex(i, 64, 2) ? 1 : 0;
  EXPECT_GT(differ, 32);
}

TEST(PixelSampler, PcgSamplersDrawTheSampleStream) {
  for (const SamplerKind kind : {SamplerKind::Independent, SamplerKind::Stratified}) {
    PixelSampler sampler(kind, 9, 1234, 5, 16);
    Pcg32 rng = pixelSampleRng(9, 1234, 5);
    const Vec2 a = sampler.next2D();
    EXPECT_EQ(a.x, rng.nextFloat());
    EXPECT_EQ(a.y, rng.nextFloat());
    EXPECT_EQ(sampler.next1D(), rng.nextFloat());
    EXPECT_EQ(sampler.rng().nextU32(), rng.nextU32());
  }
}

/// Dimension `call` (the call-th next2D) of samples [0, count) of a pixel.
std::vector<Vec2> sobolPoints(std::uint64_t seed, std::uint32_t pixel, int call, std::uint32_t count) {
  std::vector<Vec2> points;
  for (std::uint32_t s = 0; s < count; ++s) {
    PixelSampler sampler(SamplerKind::Sobol, seed, pixel, s, count);
    for (int c = 0; c < call; ++c) sampler.next2D();
    points.push_back(sampler.next2D());
  }
  return points;
}

TEST(PixelSampler, SobolDimensionsOfAPixelAreNetsAndPadded) {
  const int k = 6;
  const std::uint32_t count = 1u << k;
  std::vector<std::vector<Vec2>> calls;
  for (int call = 0; call < 6; ++call) {
    calls.push_back(sobolPoints(3, 777, call, count));
    std::vector<std::uint32_t> xs, ys;
    for (const Vec2& p : calls.back()) {
      xs.push_back(toFixed(p.x));
      ys.push_back(toFixed(p.y));
    }
    EXPECT_TRUE(isNet(xs, ys, k)) << "call " << call;
  }
  // 1D calls are stratified in count intervals.
  std::set<int> cells;
  for (std::uint32_t s = 0; s < count; ++s) {
    PixelSampler sampler(SamplerKind::Sobol, 3, 777, s, count);
    sampler.next2D();
    cells.insert(int(sampler.next1D() * float(count)));
  }
  EXPECT_EQ(cells.size(), count);
  // Padding: without the per-call shuffle, calls 0 and 1 would give sample s
  // x coordinates whose first digit is the same digit of s flipped by the
  // scramble, so that they agree for all samples or none; shuffled, about
  // half agree. Over 16 pixels none may be all or nothing.
  for (std::uint32_t pixel = 0; pixel < 16; ++pixel) {
    const std::vector<Vec2> first = sobolPoints(3, pixel, 0, count), second = sobolPoints(3, pixel, 1, count);
    int agree = 0;
    for (std::uint32_t s = 0; s < count; ++s) agree += (first[s].x < 0.5f) == (second[s].x < 0.5f) ? 1 : 0;
    EXPECT_GT(agree, 8) << "pixel " << pixel;
    EXPECT_LT(agree, 56) << "pixel " << pixel;
  }
  // Neighbouring pixels get other points; the same arguments the same bits.
  const std::vector<Vec2> neighbour = sobolPoints(3, 778, 0, count);
  int same = 0;
  for (std::uint32_t s = 0; s < count; ++s) same += neighbour[s] == calls[0][s] ? 1 : 0;
  EXPECT_LT(same, 4);
  EXPECT_EQ(sobolPoints(3, 777, 2, count), calls[2]);
  EXPECT_NE(sobolPoints(4, 777, 2, count), calls[2]);
}

TEST(PixelSampler, SobolCountsThatAreNoPowerOfTwoAndSamplesPastTheCount) {
  // 144 samples (a square count) take the sequence's first 144 points: every
  // 1/128 x 1/1 interval (the finest power of two below) holds at least one.
  std::set<int> cells;
  const std::vector<Vec2> points = sobolPoints(1, 5, 0, 144);
  for (const Vec2& p : points) cells.insert(int(p.x * 128.0f));
  EXPECT_EQ(cells.size(), 128u);
  // Adaptive sampling's samples past the count continue the sequence instead
  // of repeating points: samples [16, 32) of count 16 are a net of their own.
  std::vector<std::uint32_t> xs, ys;
  for (std::uint32_t s = 16; s < 32; ++s) {
    PixelSampler sampler(SamplerKind::Sobol, 1, 5, s, 16);
    const Vec2 p = sampler.next2D();
    PixelSampler earlier(SamplerKind::Sobol, 1, 5, s - 16, 16);
    EXPECT_NE(p, earlier.next2D());
    xs.push_back(toFixed(p.x));
    ys.push_back(toFixed(p.y));
  }
  EXPECT_TRUE(isNet(xs, ys, 4));
}

}  // namespace
}  // namespace penumbra::test
