#pragma once
// The kernels of the Jacobi gather out_i = sum_j F_ij b_j (internal to
// radiosity/). Every kernel gives every row bit-for-bit the result of the
// scalar definition: even j summed into s, odd j into t, in order of j, each
// product and sum rounded to double (no FMA), s + t at the end. The wider
// kernels only do several rows at once, one row's even and odd sums in two
// lanes, so that the rows share every load of b (which, not F, otherwise
// bounds the loop). Results therefore depend neither on the CPU nor on how
// the rows are shared out between threads. A row's columns j, j + 1 are read
// as one 8-byte load with _mm_loadu_si64: a row is only float-aligned, and
// the same load through a double* (_mm_load_sd) reads a misaligned double,
// undefined behaviour that UBSan stops at.
#include <cstddef>
#include <span>
#include <string_view>

#include "engine/math.h"

namespace penumbra::detail {

/// F (n x n floats, row-major) and b split by channel.
struct GatherInput {
  const float* f;
  std::size_t n;
  const double* b[3];
};

/// Floats ahead of the current column at which the kernels prefetch each row
/// of a pass: the hardware prefetchers do not keep eight rows' streams ahead
/// (measured, bench/jacobi_cpu.md).
inline constexpr std::size_t kPrefetchAhead = 256;

/// The kernels, widest last. avx2 and avx512 run only where the CPU has them.
enum class GatherPath { scalar, sse2, avx2, avx512 };

std::string_view gatherPathName(GatherPath path);
/// Whether this build and this CPU can run `path`.
bool gatherPathSupported(GatherPath path);
/// The widest supported path (checked once).
GatherPath fastestGatherPath();

/// out[i - begin] for rows [begin, end).
void gatherRows(GatherPath path, const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out);

// The kernels themselves; gatherRows dispatches to them.
void gatherRowsScalar(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out);
void gatherRowsSse2(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out);
void gatherRowsAvx2(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out);
void gatherRowsAvx512(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out);

}  // namespace penumbra::detail
