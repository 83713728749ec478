#include "raytrace/filter.h"

#include <string>

#include "engine/sampling.h"

namespace penumbra {

namespace {

/// Bins of the tabulated filters over [-r, r]: the weights f / pdf vary only
/// within a bin, by well under a percent at this resolution.
constexpr int kFilterBins = 256;

/// Mitchell and Netravali's cubic on |x| <= 2, with B = C = 1/3 as they recommend.
float mitchell1D(float x) {
  constexpr float b = 1.0f / 3.0f, c = 1.0f / 3.0f;
  x = std::fabs(x);
  if (x <= 1.0f)
    return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) * (1.0f / 6.0f);
  if (x <= 2.0f)
    return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) *
           (1.0f / 6.0f);
  return 0.0f;
}

}  // namespace

const char* filterName(FilterKind kind) {
  switch (kind) {
    case FilterKind::Box: return "box";
    case FilterKind::Tent: return "tent";
    case FilterKind::Gaussian: return "gaussian";
    case FilterKind::Mitchell: return "mitchell";
  }
  return "unknown";
}

Result<Filter> Filter::make(FilterKind kind, float radius) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    return Error{std::string("the ") + filterName(kind) + " filter's radius is " + std::to_string(radius) +
                 "; it must be a positive number of pixels (1.5 is usual)"};
  return Filter(kind, radius);
}

Filter::Filter(FilterKind kind, float radius) : kind_(kind), radius_(radius) {
  if (kind_ == FilterKind::Gaussian || kind_ == FilterKind::Mitchell) tabulate();
}

float Filter::evaluate1D(float x) const {
  if (!(std::fabs(x) <= radius_)) return 0.0f;
  switch (kind_) {
    case FilterKind::Box: return 1.0f;
    case FilterKind::Tent: return radius_ - std::fabs(x);
    case FilterKind::Gaussian: {
      // Shifted down by its value at the radius so that it reaches zero there, as pbrt's does.
      const float sigma = radius_ / 3.0f;
      const float inv = 1.0f / (2.0f * sigma * sigma);
      return glm::max(0.0f, std::exp(-x * x * inv) - std::exp(-radius_ * radius_ * inv));
    }
    case FilterKind::Mitchell: return mitchell1D(2.0f * x / radius_);
  }
  return 0.0f;
}

void Filter::tabulate() {
  const float h = 2.0f * radius_ / float(kFilterBins);
  binValues_.resize(kFilterBins);
  double absSum = 0.0, integral = 0.0;
  constexpr int kSub = 16;  // quadrature points per bin for the filter's integral
  for (int i = 0; i < kFilterBins; ++i) {
    const float x0 = -radius_ + float(i) * h;
    // Simpson's rule of |f| over the bin: positive wherever f is not zero
    // throughout, so every position f can give has a nonzero density.
    binValues_[i] = (std::fabs(evaluate1D(x0)) + 4.0f * std::fabs(evaluate1D(x0 + 0.5f * h)) +
                     std::fabs(evaluate1D(x0 + h))) / 6.0f;
    absSum += binValues_[i];
    for (int k = 0; k < kSub; ++k) integral += double(evaluate1D(x0 + (float(k) + 0.5f) * h / kSub)) * h / kSub;
  }
  cdf_ = buildCdf(binValues_);
  // pdf(x) = binValue / (h * absSum); the weight f / (pdf * integral) has expectation 1.
  binWeightScale_ = float(double(h) * absSum / integral);
}

float Filter::sample1D(float u, float& weight) const {
  switch (kind_) {
    case FilterKind::Box:
      weight = 1.0f;
      return glm::clamp((2.0f * u - 1.0f) * radius_, -radius_, radius_);
    case FilterKind::Tent:
      // Inverse CDF of the triangle: each half is a quadratic in x.
      weight = 1.0f;
      return u < 0.5f ? -radius_ + radius_ * std::sqrt(2.0f * u) : radius_ - radius_ * std::sqrt(2.0f - 2.0f * u);
    case FilterKind::Gaussian:
    case FilterKind::Mitchell: {
      const Distribution1DView d{cdf_.data(), kFilterBins, 1.0f};
      float mass;
      const int bin = d.sample(u, mass);
      const float within = mass > 0.0f ? glm::clamp((u - cdf_[bin]) / mass, 0.0f, 1.0f) : 0.5f;
      const float h = 2.0f * radius_ / float(kFilterBins);
      const float x = glm::clamp(-radius_ + (float(bin) + within) * h, -radius_, radius_);
      weight = evaluate1D(x) / binValues_[bin] * binWeightScale_;
      return x;
    }
  }
  weight = 0.0f;
  return 0.0f;
}

FilterSample Filter::sample(Vec2 u) const {
  float wx, wy;
  const float x = sample1D(u.x, wx);
  const float y = sample1D(u.y, wy);
  return {Vec2(x, y), wx * wy};
}

}  // namespace penumbra
