#include "raytrace/filter.h"

#include "raytrace/render_checks.h"

namespace penumbra {

Result<Filter> Filter::make(FilterKind kind, float radius) {
  if (Status s = checkFilterRadius(kind, radius); !s) return Error{s.message()};
  return Filter(kind, radius);
}

Filter::Filter(FilterKind kind, float radius) : kind_(kind), radius_(radius) {
  if (isTabulatedFilter(kind_)) table_ = tabulateFilter(kind_, radius_);
}

FilterSample Filter::sample(Vec2 u) const {
  const FilterView filter = view();
  float wx, wy;
  const float x = filter.sample1D(u.x, wx);
  const float y = filter.sample1D(u.y, wy);
  return {Vec2(x, y), wx * wy};
}

}  // namespace penumbra
