#include "raytrace/filter.h"

#include <cmath>

#include "engine/render_checks.h"

namespace penumbra {

Result<Filter> Filter::make(FilterKind kind, float radius) {
  if (Status s = checkFilterRadius(kind, radius); !s) return s.error();
  return Filter(kind, radius);
}

Filter::Filter(FilterKind kind, float radius) : kind_(kind), radius_(radius) {
  if (!isTabulatedFilter(kind_)) return;
  table_ = tabulateFilter(kind_, radius_);
  const FilterView filter = view();
  static_assert(kFilterBins < 65536, "guide entries are 16-bit bins");
  // Each step's first bin is where the full search puts the step's lower end.
  const Distribution1DView d{filter.cdf, kFilterBins, 1.0f};
  guide_.resize(kGuideSteps + 1);
  for (int j = 0; j < kGuideSteps; ++j) {
    float mass;
    guide_[std::size_t(j)] = std::uint16_t(d.sample(float(j) / float(kGuideSteps), mass));
  }
  guide_[kGuideSteps] = std::uint16_t(kFilterBins - 1);
  // FilterView::evaluate1D's expressions, so the same floats.
  const float sigma = filter.radius / 3.0f;
  gaussianInv_ = 1.0f / (2.0f * sigma * sigma);
  gaussianEdge_ = std::exp(-filter.radius * filter.radius * gaussianInv_);
}

FilterSample Filter::sample(Vec2 u) const {
  float wx, wy;
  const float x = sample1D(u.x, wx);
  const float y = sample1D(u.y, wy);
  return {Vec2(x, y), wx * wy};
}

float Filter::sample1D(float u, float& weight) const {
  const FilterView filter = view();
  if (guide_.empty()) return filter.sample1D(u, weight);
  // Distribution1DView::sample's search, started from u's step: the bin b
  // with cdf[b] <= u < cdf[b + 1] lies between the step's first bin and the
  // next step's (inclusive), and that bin is unique, so the answer is the same.
  const float clamped = glm::clamp(u, 0.0f, 0x1.fffffep-1f);
  if (!(clamped >= 0.0f)) return filter.sample1D(u, weight);  // NaN: no step to start from
  const int step = int(clamped * float(kGuideSteps));
  const Distribution1DView d{filter.cdf, kFilterBins, 1.0f};
  float mass;
  const int bin = d.sampleWithin(clamped, guide_[std::size_t(step)], guide_[std::size_t(step) + 1] + 1, mass);
  const float x = filter.positionInBin(bin, u);
  // The gaussian with its two constants computed once (evaluate1D's expressions, so the same floats).
  const float value = filter.kind == FilterKind::Gaussian
                          ? (std::fabs(x) <= filter.radius ? glm::max(0.0f, std::exp(-x * x * gaussianInv_) - gaussianEdge_) : 0.0f)
                          : filter.evaluate1D(x);
  weight = filter.weightInBin(bin, value);
  return x;
}

}  // namespace penumbra
