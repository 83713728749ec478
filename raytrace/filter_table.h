#pragma once
// The arithmetic of raytrace/filter.h's filters, written once for the CPU's
// Filter and the GPU wavefront renderer (cuda/wavefront_view.h): a filter's
// value along one axis, the table of |f| that the gaussian and mitchell
// filters are sampled from, and the sampling of one axis. FilterView reads
// its table through raw pointers, so kernels read it from device memory and
// the CPU from its own vectors; only tabulateFilter (host code) builds one.
#include <cmath>
#include <vector>

#include "engine/hostdevice.h"
#include "engine/math.h"
#include "engine/sampling.h"
#include "engine/settings.h"

namespace penumbra {

/// Bins of the tabulated filters over [-r, r]: the weights f / pdf vary only
/// within a bin, by well under a percent at this resolution.
inline constexpr int kFilterBins = 256;

/// Mitchell and Netravali's cubic on |x| <= 2, with B = C = 1/3 as they recommend.
PN_HOST_DEVICE inline float mitchell1D(float x) {
  constexpr float b = 1.0f / 3.0f, c = 1.0f / 3.0f;
  x = std::fabs(x);
  if (x <= 1.0f)
    return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) * (1.0f / 6.0f);
  if (x <= 2.0f)
    return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) *
           (1.0f / 6.0f);
  return 0.0f;
}

/// Gaussian and mitchell are sampled from a table; box and tent in closed form.
PN_HOST_DEVICE inline bool isTabulatedFilter(FilterKind kind) {
  return kind == FilterKind::Gaussian || kind == FilterKind::Mitchell;
}

/// A filter, with its table when it has one (null pointers otherwise).
struct FilterView {
  FilterKind kind = FilterKind::Box;
  float radius = 0.5f;
  const float* binValues = nullptr;  // |f| in kFilterBins equal bins over [-r, r]
  const float* cdf = nullptr;        // their normalised CDF, kFilterBins + 1 entries
  float binWeightScale = 1.0f;       // turns f / |f_bin| into f / (pdf * integral of f)

  /// The filter's value along one axis; zero outside [-radius, radius].
  PN_HOST_DEVICE float evaluate1D(float x) const {
    if (!(std::fabs(x) <= radius)) return 0.0f;
    switch (kind) {
      case FilterKind::Box: return 1.0f;
      case FilterKind::Tent: return radius - std::fabs(x);
      case FilterKind::Gaussian: {
        // Shifted down by its value at the radius so that it reaches zero there, as pbrt's does.
        const float sigma = radius / 3.0f;
        const float inv = 1.0f / (2.0f * sigma * sigma);
        return glm::max(0.0f, std::exp(-x * x * inv) - std::exp(-radius * radius * inv));
      }
      case FilterKind::Mitchell: return mitchell1D(2.0f * x / radius);
    }
    return 0.0f;
  }

  /// An offset along one axis drawn from the filter's distribution for u in
  /// [0,1), and its weight f / pdf (scaled so that its expected value is 1).
  PN_HOST_DEVICE float sample1D(float u, float& weight) const {
    switch (kind) {
      case FilterKind::Box:
        weight = 1.0f;
        return glm::clamp((2.0f * u - 1.0f) * radius, -radius, radius);
      case FilterKind::Tent:
        // Inverse CDF of the triangle: each half is a quadratic in x.
        weight = 1.0f;
        return u < 0.5f ? -radius + radius * std::sqrt(2.0f * u) : radius - radius * std::sqrt(2.0f - 2.0f * u);
      case FilterKind::Gaussian:
      case FilterKind::Mitchell: {
        const Distribution1DView d{cdf, kFilterBins, 1.0f};
        float mass;
        const int bin = d.sample(u, mass);
        const float x = positionInBin(bin, u);
        weight = weightInBin(bin, evaluate1D(x));
        return x;
      }
    }
    weight = 0.0f;
    return 0.0f;
  }

  /// A tabulated filter's offset for u once the CDF search has found u's bin
  /// (cdf[bin] <= u < cdf[bin + 1]): linear within the bin.
  PN_HOST_DEVICE float positionInBin(int bin, float u) const {
    const float mass = cdf[bin + 1] - cdf[bin];
    const float within = mass > 0.0f ? glm::clamp((u - cdf[bin]) / mass, 0.0f, 1.0f) : 0.5f;
    const float h = 2.0f * radius / float(kFilterBins);
    return glm::clamp(-radius + (float(bin) + within) * h, -radius, radius);
  }

  /// The weight f / pdf of an offset in `bin` where the filter's value is `value`.
  PN_HOST_DEVICE float weightInBin(int bin, float value) const { return value / binValues[bin] * binWeightScale; }
};

/// The table a FilterView of a tabulated filter points into.
struct FilterTable {
  std::vector<float> binValues;  // kFilterBins
  std::vector<float> cdf;        // kFilterBins + 1
  float binWeightScale = 1.0f;
};

/// The table of a gaussian or mitchell filter (host code).
inline FilterTable tabulateFilter(FilterKind kind, float radius) {
  const FilterView filter{kind, radius};
  const float h = 2.0f * radius / float(kFilterBins);
  FilterTable table;
  table.binValues.resize(kFilterBins);
  double absSum = 0.0, integral = 0.0;
  constexpr int kSub = 16;  // quadrature points per bin for the filter's integral
  for (int i = 0; i < kFilterBins; ++i) {
    const float x0 = -radius + float(i) * h;
    // Simpson's rule of |f| over the bin: positive wherever f is not zero
    // throughout, so every position f can give has a nonzero density.
    float& bin = table.binValues[std::size_t(i)];
    bin = (std::fabs(filter.evaluate1D(x0)) + 4.0f * std::fabs(filter.evaluate1D(x0 + 0.5f * h)) +
           std::fabs(filter.evaluate1D(x0 + h))) / 6.0f;
    absSum += bin;
    for (int k = 0; k < kSub; ++k) integral += double(filter.evaluate1D(x0 + (float(k) + 0.5f) * h / kSub)) * h / kSub;
  }
  table.cdf = buildCdf(table.binValues);
  // pdf(x) = binValue / (h * absSum); the weight f / (pdf * integral) has expectation 1.
  table.binWeightScale = float(double(h) * absSum / integral);
  return table;
}

/// The view of a filter over `table` (empty for box and tent).
inline FilterView filterView(FilterKind kind, float radius, const FilterTable& table) {
  return {kind, radius, table.binValues.empty() ? nullptr : table.binValues.data(),
          table.cdf.empty() ? nullptr : table.cdf.data(), table.binWeightScale};
}

}  // namespace penumbra
