// The Jacobi gather's kernels against the scalar definition of each row's sum
// (even j into s, odd j into t, each product and sum rounded to double, s + t
// at the end), bit for bit, on random F and B; and the choice of kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "radiosity/solver_common.h"

namespace penumbra::detail {
namespace {

/// The definition, written out here independently of the library. The product
/// goes through a volatile so that no compiler contracts it into an FMA.
DVec3 definition(const FormFactorMatrix& f, const ChannelVectors& b, std::size_t i) {
  DVec3 s(0.0), t(0.0);
  for (std::size_t j = 0; j < f.size(); ++j)
    for (int c = 0; c < 3; ++c) {
      volatile double product = double(f(i, j)) * b.c[c][j];
      (j % 2 == 0 ? s : t)[c] += product;
    }
  return s + t;
}

/// Entries over many binades and both signs, some exactly zero, so that a sum
/// in another order or a fused multiply-add would change low bits.
struct RandomSystem {
  FormFactorMatrix f;
  ChannelVectors b;
  RandomSystem(std::size_t n, std::uint32_t seed) : f(n), b(n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.5, 1.0);
    std::uniform_int_distribution<int> exponent(-24, 0), sign(0, 1), zero(0, 15);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        f(i, j) = zero(rng) == 0 ? 0.0f : float(std::ldexp(unit(rng), exponent(rng)) * (sign(rng) ? -1 : 1));
    for (auto& channel : b.c)
      for (double& x : channel) x = std::ldexp(unit(rng), exponent(rng) + 12) * (sign(rng) ? -1 : 1);
  }
};

std::vector<GatherPath> supportedPaths() {
  std::vector<GatherPath> paths;
  for (GatherPath p : {GatherPath::scalar, GatherPath::sse2, GatherPath::avx2, GatherPath::avx512})
    if (gatherPathSupported(p)) paths.push_back(p);
  return paths;
}

/// Rows whose result differs in any bit from the definition's.
int mismatches(const std::vector<DVec3>& got, const std::vector<DVec3>& want, std::size_t offset = 0) {
  int count = 0;
  for (std::size_t k = 0; k < got.size(); ++k)
    if (!(got[k] == want[k + offset])) {
      if (count++ == 0)
        ADD_FAILURE() << "row " << k + offset << ": (" << got[k].x << ", " << got[k].y << ", " << got[k].z
                      << ") vs the definition's (" << want[k + offset].x << ", " << want[k + offset].y << ", "
                      << want[k + offset].z << ")";
    }
  return count;
}

TEST(Gather, EveryKernelGivesTheDefinitionsBits) {
  for (std::size_t n : {1, 2, 3, 5, 63, 64, 65, 1000}) {
    const RandomSystem system(n, std::uint32_t(n));
    std::vector<DVec3> want(n);
    for (std::size_t i = 0; i < n; ++i) want[i] = definition(system.f, system.b, i);
    for (GatherPath path : supportedPaths()) {
      SCOPED_TRACE(testing::Message() << "n = " << n << ", " << gatherPathName(path));
      std::vector<DVec3> got;
      gather(system.f, system.b, got, path);
      ASSERT_EQ(got.size(), n);
      EXPECT_EQ(mismatches(got, want), 0);
    }
  }
}

TEST(Gather, RowRangesOfEveryLengthGiveTheDefinitionsBits) {
  // Ranges that start and end anywhere, so each kernel's passes of several
  // rows end in every possible remainder of single rows.
  const std::size_t n = 67;
  const RandomSystem system(n, 7);
  std::vector<DVec3> want(n);
  for (std::size_t i = 0; i < n; ++i) want[i] = definition(system.f, system.b, i);
  const GatherInput in{system.f.row(0).data(), n, {system.b.c[0].data(), system.b.c[1].data(), system.b.c[2].data()}};
  for (GatherPath path : supportedPaths())
    for (std::size_t begin = 0; begin < 9; ++begin)
      for (std::size_t end = begin; end <= begin + 19; ++end) {
        SCOPED_TRACE(testing::Message() << gatherPathName(path) << ", rows [" << begin << ", " << end << ")");
        std::vector<DVec3> got(end - begin);
        gatherRows(path, in, begin, end, got.data());
        EXPECT_EQ(mismatches(got, want, begin), 0);
      }
}

TEST(Gather, DispatchPicksTheWidestKernelThisCpuRuns) {
  const GatherPath chosen = fastestGatherPath();
  EXPECT_TRUE(gatherPathSupported(chosen));
  EXPECT_TRUE(gatherPathSupported(GatherPath::scalar));
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const GatherPath widest = __builtin_cpu_supports("avx512f") ? GatherPath::avx512
                            : __builtin_cpu_supports("avx2")  ? GatherPath::avx2
                                                              : GatherPath::sse2;
  EXPECT_EQ(gatherPathName(chosen), gatherPathName(widest));
  EXPECT_EQ(gatherPathSupported(GatherPath::avx512), bool(__builtin_cpu_supports("avx512f")));
  EXPECT_EQ(gatherPathSupported(GatherPath::avx2), bool(__builtin_cpu_supports("avx2")));
#else
  EXPECT_EQ(gatherPathName(chosen), gatherPathName(GatherPath::scalar));
#endif
  // The gather every solver calls (the chosen kernel) gives the definition's bits too.
  const std::size_t n = 65;
  const RandomSystem system(n, 3);
  std::vector<DVec3> want(n), got;
  for (std::size_t i = 0; i < n; ++i) want[i] = definition(system.f, system.b, i);
  gather(system.f, system.b, got);
  EXPECT_EQ(mismatches(got, want), 0);
}

}  // namespace
}  // namespace penumbra::detail
