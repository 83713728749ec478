#include "radiosity/memory.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>
#include <string>

#include "radiosity/system.h"

namespace penumbra {

Status checkDenseFormFactorsFit(std::size_t n, double availableBytes, double fraction) {
  const double needed = FormFactorMatrix::bytesFor(n);
  const double usable = fraction * availableBytes;
  if (needed <= usable) return {};
  const double gib = 1024.0 * 1024.0 * 1024.0;
  const double fittingElements = std::floor(std::sqrt(usable / sizeof(float)));
  return Error{fmt::format(
      "the dense form-factor matrix for {} elements needs {:.2f} GiB ({} x {} floats) but only {:.2f} GiB of the "
      "{:.2f} GiB available may be used; use larger elements (raise radiosity.max_element_area so that at most {:.0f} "
      "elements remain, an area {:.1f} times larger), --solver southwell, which computes one row of F at a time "
      "in O(n) memory, or --solver hierarchical, which needs no F",
      n, needed / gib, n, n, usable / gib, availableBytes / gib, fittingElements,
      double(n) / std::max(1.0, fittingElements))};
}

double measureReadBandwidth(std::size_t bytes) {
  std::vector<float> buffer(std::max<std::size_t>(bytes / sizeof(float), 1024), 1.0f);
  double best = 0.0;
  for (int pass = 0; pass < 4; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    const double sum = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, buffer.size(), 1 << 16), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double acc) {
          // Sixteen independent float sums: one add chain would time the adds'
          // latency (about 4 bytes per 4 cycles), not the memory.
          float lane[16] = {};
          std::size_t k = r.begin();
          for (; k + 16 <= r.end(); k += 16)
            for (int l = 0; l < 16; ++l) lane[l] += buffer[k + l];
          for (; k != r.end(); ++k) lane[0] += buffer[k];
          double local = 0.0;
          for (const float v : lane) local += v;
          return acc + local;
        },
        [](double a, double b) { return a + b; });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (sum != double(buffer.size())) return 0.0;  // keeps the reads from being optimised away
    if (seconds > 0.0) best = std::max(best, double(buffer.size() * sizeof(float)) / seconds);
  }
  return best;
}

}  // namespace penumbra
