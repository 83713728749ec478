// GuidedFilter against Filter, which it must match bit for bit: every
// filter kind, random u, u on the guide's steps and on the CDF's own
// breakpoints; and the camera samples made from either.
#include "raytrace/guided_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "engine/rng.h"

namespace penumbra::test {
namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSameSample(const Filter& filter, const GuidedFilter& guided, Vec2 u) {
  const FilterSample a = filter.sample(u), b = guided.sample(u);
  ASSERT_TRUE(sameBits(a.offset.x, b.offset.x) && sameBits(a.offset.y, b.offset.y))
      << filterName(filter.kind()) << " u (" << u.x << ", " << u.y << "): " << a.offset.x << " against " << b.offset.x;
  ASSERT_TRUE(sameBits(a.weight, b.weight)) << filterName(filter.kind()) << " u (" << u.x << ", " << u.y << ")";
}

TEST(GuidedFilter, SameSamplesAsTheFilter) {
  for (const FilterKind kind : {FilterKind::Box, FilterKind::Tent, FilterKind::Gaussian, FilterKind::Mitchell})
    for (const float radius : {0.5f, 1.5f, 2.0f}) {
      const Filter filter = Filter::make(kind, radius).value();
      const GuidedFilter guided(filter);
      std::vector<float> us = {0.0f, 0x1p-30f, 0.5f, 0x1.fffffep-1f, 1.0f, -0.25f, 1.5f, std::nanf("")};
      for (int j = 0; j <= GuidedFilter::kGuideSteps; ++j) {
        const float step = float(j) / float(GuidedFilter::kGuideSteps);
        us.insert(us.end(), {step, std::nextafter(step, 0.0f), std::nextafter(step, 1.0f)});
      }
      const FilterView view = filter.view();
      if (view.cdf)
        for (int b = 0; b <= kFilterBins; ++b)
          us.insert(us.end(), {view.cdf[b], std::nextafter(view.cdf[b], 0.0f), std::nextafter(view.cdf[b], 1.0f)});
      for (const float u : us) expectSameSample(filter, guided, Vec2(u, 1.0f - u));
      Pcg32 rng(7, std::uint64_t(kind));
      for (int i = 0; i < 100000; ++i) expectSameSample(filter, guided, Vec2(rng.nextFloat(), rng.nextFloat()));
    }
}

TEST(GuidedFilter, TabulatedSamplesFollowTheFilter) {
  // Half the gaussian's samples fall on each side of the centre; the weights
  // average to one (the filter's integral, normalised).
  const Filter filter = Filter::make(FilterKind::Gaussian, 1.5f).value();
  const GuidedFilter guided(filter);
  int left = 0;
  double weights = 0.0;
  const int n = 1 << 16;
  for (int i = 0; i < n; ++i) {
    const FilterSample s = guided.sample(Vec2((float(i) + 0.5f) / float(n), 0.5f));
    left += s.offset.x < 0.0f ? 1 : 0;
    weights += s.weight;
    ASSERT_LE(std::fabs(s.offset.x), 1.5f);
  }
  EXPECT_EQ(left, n / 2);
  EXPECT_NEAR(weights / n, 1.0, 0.01);
}

TEST(GuidedFilter, CameraSamplesMatchTheUnguidedOnes) {
  Camera c;
  c.eye = Vec3(1, 2, 3);
  c.lookAt = Vec3(0, 0, -4);
  c.up = Vec3(0, 1, 0);
  c.fovY = radians(45.0f);
  c.width = 64;
  c.height = 48;
  const CameraFrame camera(c);
  const Filter filter = Filter::make(FilterKind::Gaussian, 1.5f).value();
  const GuidedFilter guided(filter);
  for (int y = 0; y < c.height; y += 7)
    for (int x = 0; x < c.width; x += 5)
      for (std::uint32_t s = 0; s < 16; ++s) {
        Pcg32 a = pixelSampleRng(1, std::uint32_t(y * c.width + x), s), b = a;
        const CameraSample plain = cameraSample(camera, filter, x, y, s, 16, a);
        const CameraSample fast = cameraSample(camera, guided, x, y, s, 16, b);
        ASSERT_EQ(std::memcmp(&plain.ray, &fast.ray, sizeof plain.ray), 0) << x << ", " << y << " sample " << s;
        ASSERT_TRUE(sameBits(plain.filterWeight, fast.filterWeight));
        ASSERT_EQ(a.nextU32(), b.nextU32()) << "both drew the same numbers";
      }
}

}  // namespace
}  // namespace penumbra::test
