#include "validation/jacobi_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "engine/rng.h"

namespace penumbra::cuda {

namespace {

/// Runs body(first, last) over [0, n) in contiguous ranges, one per hardware thread.
template <class Body>
void parallelRows(std::size_t n, const Body& body) {
  const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), 64));
  const std::size_t chunk = (n + threads - 1) / threads;
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < threads && t * chunk < n; ++t)
    pool.emplace_back([&, t] { body(t * chunk, std::min(n, (t + 1) * chunk)); });
  for (std::thread& th : pool) th.join();
}

}  // namespace

RandomSystem makeRandomSystem(std::size_t n, std::uint64_t seed) {
  RandomSystem s;
  s.n = n;
  s.f.resize(n * n);
  parallelRows(n, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      Pcg32 rng(seed, 2 * i + 1);
      float* row = s.f.data() + i * n;
      double sum = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        row[j] = j == i ? 0.0f : rng.nextFloat();  // a flat patch does not see itself
        sum += row[j];
      }
      const double target = 0.5 + 0.45 * rng.nextFloat();
      const float scale = sum > 0.0 ? float(target / sum) : 0.0f;
      for (std::size_t j = 0; j < n; ++j) row[j] *= scale;
    }
  });
  Pcg32 rng(seed, 0);
  s.rho.resize(3 * n);
  s.emission.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool emits = rng.nextU32() % 16u == 0 || i == 0;
    for (int c = 0; c < 3; ++c) {
      s.rho[std::size_t(c) * n + i] = 0.2f + 0.7f * rng.nextFloat();
      s.emission[std::size_t(c) * n + i] = emits ? 1.0f + 10.0f * rng.nextFloat() : 0.0f;
    }
  }
  return s;
}

ReferenceSolution solveJacobiReference(const RandomSystem& system, double tolerance, int maxIterations) {
  const std::size_t n = system.n;
  ReferenceSolution out;
  std::vector<double> b(3 * n), next(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) b[i] = system.emission[i];
  for (int k = 0;; ++k) {
    parallelRows(n, [&](std::size_t first, std::size_t last) {
      for (std::size_t i = first; i < last; ++i) {
        const float* row = system.f.data() + i * n;
        double g[3] = {0.0, 0.0, 0.0};
        for (std::size_t j = 0; j < n; ++j) {
          const double fij = row[j];
          g[0] += fij * b[j];
          g[1] += fij * b[n + j];
          g[2] += fij * b[2 * n + j];
        }
        for (int c = 0; c < 3; ++c) {
          const std::size_t at = std::size_t(c) * n + i;
          next[at] = double(system.emission[at]) + double(system.rho[at]) * g[c];
        }
      }
    });
    double change = 0.0, size = 0.0;
    for (std::size_t i = 0; i < 3 * n; ++i) {
      change += (next[i] - b[i]) * (next[i] - b[i]);
      size += b[i] * b[i];
    }
    const double residual = size > 0.0 ? std::sqrt(change / size) : 0.0;
    out.history.push_back(residual);
    out.iterations = k;
    if (residual < tolerance || k >= maxIterations) break;
    b.swap(next);
  }
  out.radiosity = std::move(b);
  return out;
}

double relativeL2(const std::vector<float>& a, const std::vector<double>& b) {
  double difference = 0.0, size = 0.0;
  for (std::size_t i = 0; i < b.size() && i < a.size(); ++i) {
    difference += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    size += b[i] * b[i];
  }
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  return size > 0.0 ? std::sqrt(difference / size) : std::sqrt(difference);
}

}  // namespace penumbra::cuda
