#pragma once
// Filter::sample with a guide table in front of the tabulated filters' CDF
// search. The binary search over 257 CDF entries is a chain of eight
// dependent loads for every axis of every camera sample; the guide (the bin
// each of 1024 equal steps of u falls in) narrows it to the one or two bins
// under u's step. The arithmetic after the search is FilterView::sample1D's
// (raytrace/filter_table.h) with the gaussian's constant term computed once,
// so the offsets and weights are the same bits
// (tests/raytrace/guided_filter_test.cpp holds both to it).
#include <cstdint>
#include <vector>

#include "raytrace/camera_sample.h"
#include "raytrace/filter.h"

namespace penumbra {

class GuidedFilter {
 public:
  /// Steps of u per guide table: a power of two, so u * kGuideSteps is exact.
  static constexpr int kGuideSteps = 1024;

  /// `filter` must outlive this.
  explicit GuidedFilter(const Filter& filter);

  /// Filter::sample(u), bit for bit.
  FilterSample sample(Vec2 u) const {
    float wx, wy;
    const float x = sample1D(u.x, wx);
    const float y = sample1D(u.y, wy);
    return {Vec2(x, y), wx * wy};
  }

 private:
  float sample1D(float u, float& weight) const;

  FilterView view_;
  std::vector<std::uint16_t> guide_;  // kGuideSteps + 1 bins (tabulated filters only)
  float gaussianInv_ = 0.0f;          // 1 / (2 sigma^2)
  float gaussianEdge_ = 0.0f;         // exp(-r^2 / (2 sigma^2)), the value the gaussian is shifted down by
};

}  // namespace penumbra
