#include "engine/sampling.h"

namespace penumbra {

namespace {

// NaN compares false, so it lands in the zero branch too.
double usableWeight(float w) { return w > 0.0f && std::isfinite(w) ? static_cast<double>(w) : 0.0; }

}  // namespace

std::vector<float> buildCdf(const std::vector<float>& weights) {
  const std::size_t n = weights.size();
  std::vector<float> cdf(n + 1, 0.0f);
  double sum = 0.0;
  for (float w : weights) sum += usableWeight(w);
  double running = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    running += sum > 0.0 ? usableWeight(weights[i]) : 1.0;
    cdf[i + 1] = static_cast<float>(running / (sum > 0.0 ? sum : static_cast<double>(n)));
  }
  // Exactly 1, whatever the rounding, so the search always ends inside the table.
  if (n > 0) cdf[n] = 1.0f;
  return cdf;
}

float cdfTotal(const std::vector<float>& weights) {
  double sum = 0.0;
  for (float w : weights) sum += usableWeight(w);
  return static_cast<float>(sum);
}

}  // namespace penumbra
