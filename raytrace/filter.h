#pragma once
// Pixel reconstruction filters, applied the pbrt-v4 way: instead of splatting
// every sample onto all the pixels under the filter, each pixel draws its
// sample positions from the filter's own distribution and weighs each by
// f/pdf. A sample then belongs to one pixel only, so tiles never share a
// pixel and the image does not depend on how tiles are spread over threads.
//
// All four filters are separable, f(x, y) = f(x) f(y), so each axis is
// sampled by its own inverse CDF: a stratified u in [0,1)^2 stays stratified
// over the filter's support.
//
//   filter    f(x) on |x| <= r                                  sampled by
//   box       1                                                 u mapped to [-r, r]
//   tent      r - |x|                                           its exact inverse CDF
//   gaussian  exp(-x^2 / 2s^2) - exp(-r^2 / 2s^2), s = r / 3    a table of |f|
//   mitchell  Mitchell-Netravali (B = C = 1/3) of 2x / r        a table of |f|; its negative
//                                                               lobes give negative weights
//
// The arithmetic is shading/filter_table.h's, which the GPU renderer shares.
// On the CPU a guide table stands in front of the tabulated filters' CDF
// search: the binary search over 257 entries is a chain of eight dependent
// loads for every axis of every camera sample, and the guide (the bin each of
// 1024 equal steps of u falls in) narrows it to the one or two bins under u's
// step. The result is FilterView::sample1D's to the bit
// (tests/raytrace/filter_guide_test.cpp).
#include <cstdint>
#include <vector>

#include "engine/math.h"
#include "engine/settings.h"
#include "engine/status.h"
#include "shading/filter_table.h"

namespace penumbra {

struct FilterSample {
  Vec2 offset;   // from the pixel centre, in pixels, within [-r, r]^2
  float weight;  // f / pdf, scaled so that its expected value is 1
};

class Filter {
 public:
  /// Steps of u per guide table: a power of two, so u * kGuideSteps is exact.
  static constexpr int kGuideSteps = 1024;

  /// Refuses radii that are not positive and finite.
  static Result<Filter> make(FilterKind kind, float radius);

  FilterKind kind() const { return kind_; }
  float radius() const { return radius_; }
  /// The filter's value along one axis; zero outside [-radius, radius].
  float evaluate1D(float x) const { return view().evaluate1D(x); }
  float evaluate(Vec2 p) const { return evaluate1D(p.x) * evaluate1D(p.y); }
  /// A position drawn from the filter's distribution for u in [0,1)^2.
  FilterSample sample(Vec2 u) const;
  /// The filter over its own table, valid while this Filter lives.
  FilterView view() const { return filterView(kind_, radius_, table_); }

 private:
  Filter(FilterKind kind, float radius);
  float sample1D(float u, float& weight) const;

  FilterKind kind_;
  float radius_;
  FilterTable table_;                 // gaussian and mitchell only
  std::vector<std::uint16_t> guide_;  // kGuideSteps + 1 bins, tabulated filters only
  float gaussianInv_ = 0.0f;          // 1 / (2 sigma^2)
  float gaussianEdge_ = 0.0f;         // exp(-r^2 / (2 sigma^2)), the value the gaussian is shifted down by
};

}  // namespace penumbra
