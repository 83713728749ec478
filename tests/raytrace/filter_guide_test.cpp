// Filter::sample, with its guide table in front of the CDF search, against
// FilterView::sample1D, the plain search the GPU renderer shares, which it
// must match bit for bit: every filter kind, random u, u on the guide's steps
// and on the CDF's own breakpoints.
#include "raytrace/filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "engine/rng.h"
#include "engine/setting_names.h"

namespace penumbra::test {
namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// What Filter::sample gave before it had a guide.
FilterSample unguided(const Filter& filter, Vec2 u) {
  const FilterView view = filter.view();
  float wx, wy;
  const float x = view.sample1D(u.x, wx);
  const float y = view.sample1D(u.y, wy);
  return {Vec2(x, y), wx * wy};
}

void expectSameSample(const Filter& filter, Vec2 u) {
  const FilterSample a = unguided(filter, u), b = filter.sample(u);
  ASSERT_TRUE(sameBits(a.offset.x, b.offset.x) && sameBits(a.offset.y, b.offset.y))
      << settingName(filter.kind()) << " u (" << u.x << ", " << u.y << "): " << a.offset.x << " against " << b.offset.x;
  ASSERT_TRUE(sameBits(a.weight, b.weight)) << settingName(filter.kind()) << " u (" << u.x << ", " << u.y << ")";
}

TEST(FilterGuide, SameSamplesAsThePlainSearch) {
  for (const FilterKind kind : {FilterKind::Box, FilterKind::Tent, FilterKind::Gaussian, FilterKind::Mitchell})
    for (const float radius : {0.5f, 1.5f, 2.0f}) {
      const Filter filter = Filter::make(kind, radius).value();
      std::vector<float> us = {0.0f, 0x1p-30f, 0.5f, 0x1.fffffep-1f, 1.0f, -0.25f, 1.5f, std::nanf("")};
      for (int j = 0; j <= Filter::kGuideSteps; ++j) {
        const float step = float(j) / float(Filter::kGuideSteps);
        us.insert(us.end(), {step, std::nextafter(step, 0.0f), std::nextafter(step, 1.0f)});
      }
      const FilterView view = filter.view();
      if (view.cdf)
        for (int b = 0; b <= kFilterBins; ++b)
          us.insert(us.end(), {view.cdf[b], std::nextafter(view.cdf[b], 0.0f), std::nextafter(view.cdf[b], 1.0f)});
      for (const float u : us) expectSameSample(filter, Vec2(u, 1.0f - u));
      Pcg32 rng(7, std::uint64_t(kind));
      for (int i = 0; i < 100000; ++i) expectSameSample(filter, Vec2(rng.nextFloat(), rng.nextFloat()));
    }
}

TEST(FilterGuide, TabulatedSamplesFollowTheFilter) {
  // Half the gaussian's samples fall on each side of the centre; the weights
  // average to one (the filter's integral, normalised).
  const Filter filter = Filter::make(FilterKind::Gaussian, 1.5f).value();
  int left = 0;
  double weights = 0.0;
  const int n = 1 << 16;
  for (int i = 0; i < n; ++i) {
    const FilterSample s = filter.sample(Vec2((float(i) + 0.5f) / float(n), 0.5f));
    left += s.offset.x < 0.0f ? 1 : 0;
    weights += s.weight;
    ASSERT_LE(std::fabs(s.offset.x), 1.5f);
  }
  EXPECT_EQ(left, n / 2);
  EXPECT_NEAR(weights / n, 1.0, 0.01);
}

TEST(FilterGuide, ACopiedFilterSamplesLikeItsOriginal) {
  // The guide lives in the Filter by value: a copy (Result<Filter> moves and
  // copies them) must not point into the original's table.
  std::vector<Filter> filters;
  filters.push_back(Filter::make(FilterKind::Mitchell, 2.0f).value());
  const Filter copy = filters.front();
  filters.clear();
  const Filter fresh = Filter::make(FilterKind::Mitchell, 2.0f).value();
  Pcg32 rng(3, 5);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 u(rng.nextFloat(), rng.nextFloat());
    const FilterSample a = copy.sample(u), b = fresh.sample(u);
    ASSERT_TRUE(sameBits(a.offset.x, b.offset.x) && sameBits(a.weight, b.weight)) << i;
  }
}

}  // namespace
}  // namespace penumbra::test
