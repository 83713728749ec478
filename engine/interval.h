#pragma once
// A closed range of ray parameters or coordinates, reused for ray extents,
// box slabs and (in csg/) solid spans.
#include "engine/math.h"

namespace penumbra {

struct Interval {  // 8 bytes
  float lo = kInfinity;
  float hi = -kInfinity;

  PN_HOST_DEVICE constexpr Interval() = default;
  PN_HOST_DEVICE constexpr Interval(float low, float high) : lo(low), hi(high) {}

  PN_HOST_DEVICE static constexpr Interval everything() { return {-kInfinity, kInfinity}; }
  PN_HOST_DEVICE bool empty() const { return !(lo <= hi); }
  PN_HOST_DEVICE bool contains(float x) const { return lo <= x && x <= hi; }
  /// Strictly inside: what a ray extent uses, so a hit exactly at t_min is not taken again.
  PN_HOST_DEVICE bool surrounds(float x) const { return lo < x && x < hi; }
  PN_HOST_DEVICE float size() const { return hi - lo; }
  PN_HOST_DEVICE Interval intersect(const Interval& o) const {
    return {glm::max(lo, o.lo), glm::min(hi, o.hi)};
  }
};

}  // namespace penumbra
