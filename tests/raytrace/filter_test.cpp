// The filters' sample positions follow the filter's own shape: the weighted
// moments of the samples match the moments of f computed here by quadrature
// of the textbook formulas, for every filter, Mitchell's negative lobes included.
#include "raytrace/filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/rng.h"
#include "engine/setting_names.h"

namespace penumbra::test {
namespace {

// The filters as their papers define them, written out independently of filter.cpp.
float boxF(float, float) { return 1.0f; }
float tentF(float x, float r) { return std::max(0.0f, r - std::fabs(x)); }
float gaussianF(float x, float r) {
  const double s = r / 3.0;
  return float(std::max(0.0, std::exp(-x * x / (2 * s * s)) - std::exp(-double(r) * r / (2 * s * s))));
}
float mitchellF(float x, float r) {
  const double b = 1.0 / 3.0, c = 1.0 / 3.0;
  const double t = std::fabs(2.0 * x / r);
  if (t < 1) return float(((12 - 9 * b - 6 * c) * t * t * t + (-18 + 12 * b + 6 * c) * t * t + (6 - 2 * b)) / 6);
  if (t < 2)
    return float(((-b - 6 * c) * t * t * t + (6 * b + 30 * c) * t * t + (-12 * b - 48 * c) * t + (8 * b + 24 * c)) / 6);
  return 0.0f;
}

struct Case {
  FilterKind kind;
  float radius;
  float (*f)(float, float);
};

const Case kCases[] = {{FilterKind::Box, 0.5f, boxF},
                       {FilterKind::Tent, 1.0f, tentF},
                       {FilterKind::Gaussian, 1.5f, gaussianF},
                       {FilterKind::Mitchell, 2.0f, mitchellF}};

/// The integral of f(x) g(x) over [-r, r], by the midpoint rule on a fine grid.
double integrate(const Case& c, const std::function<double(double)>& g) {
  const int n = 200000;
  const double h = 2.0 * c.radius / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = -c.radius + (i + 0.5) * h;
    sum += c.f(float(x), c.radius) * g(x) * h;
  }
  return sum;
}

TEST(Filter, EvaluateMatchesTheTextbookFormulas) {
  for (const Case& c : kCases) {
    const Filter filter = Filter::make(c.kind, c.radius).value();
    for (float x : {-0.9f * c.radius, -0.3f * c.radius, 0.0f, 0.45f * c.radius, 0.7f * c.radius})
      EXPECT_NEAR(filter.evaluate1D(x), c.f(x, c.radius), 1e-5f) << settingName(c.kind) << " at " << x;
    EXPECT_EQ(filter.evaluate1D(1.01f * c.radius), 0.0f);
  }
}

TEST(Filter, SamplesStayWithinTheRadius) {
  Pcg32 rng(7, 3);
  for (const Case& c : kCases) {
    const Filter filter = Filter::make(c.kind, c.radius).value();
    for (int i = 0; i < 10000; ++i) {
      const FilterSample s = filter.sample(Vec2(rng.nextFloat(), rng.nextFloat()));
      ASSERT_LE(std::fabs(s.offset.x), c.radius);
      ASSERT_LE(std::fabs(s.offset.y), c.radius);
      ASSERT_TRUE(std::isfinite(s.weight));
    }
    // The extremes of u land on the edges of the support.
    EXPECT_NEAR(filter.sample(Vec2(0.0f)).offset.x, -c.radius, 0.02f * c.radius) << settingName(c.kind);
    EXPECT_NEAR(filter.sample(Vec2(0x1.fffffep-1f)).offset.x, c.radius, 0.02f * c.radius) << settingName(c.kind);
  }
}

TEST(Filter, WeightedSampleMomentsMatchTheFilter) {
  // With n stratified u, sum(w g(x)) / sum(w) estimates the integral of f g
  // over the integral of f. The second and fourth moments pin down the shape.
  const int n = 1 << 16;
  for (const Case& c : kCases) {
    const Filter filter = Filter::make(c.kind, c.radius).value();
    double w = 0, wx2 = 0, wx4 = 0;
    Pcg32 rng(1, 2);
    // u.y = 1/2 puts y at the centre, whose weight factor wy is the square
    // root of the weight of the sample at the centre on both axes.
    const double wy = std::sqrt(double(filter.sample(Vec2(0.5f)).weight));
    for (int i = 0; i < n; ++i) {
      const float u = (float(i) + rng.nextFloat()) / float(n);
      const FilterSample s = filter.sample(Vec2(u, 0.5f));
      const double x = s.offset.x;
      w += s.weight / wy;
      wx2 += s.weight / wy * x * x;
      wx4 += s.weight / wy * x * x * x * x;
    }
    const double f0 = integrate(c, [](double) { return 1.0; });
    const double f2 = integrate(c, [](double x) { return x * x; });
    const double f4 = integrate(c, [](double x) { return x * x * x * x; });
    EXPECT_NEAR(wx2 / w, f2 / f0, 2e-3 * c.radius * c.radius) << settingName(c.kind);
    EXPECT_NEAR(wx4 / w, f4 / f0, 4e-3 * std::pow(c.radius, 4)) << settingName(c.kind);
    // The weights are f / pdf scaled to average one.
    EXPECT_NEAR(w / n, 1.0, 2e-3) << settingName(c.kind);
  }
  // Closed forms for the first two: r^2 / 3 and r^2 / 6.
  EXPECT_NEAR(integrate(kCases[0], [](double x) { return x * x; }) / integrate(kCases[0], [](double) { return 1.0; }),
              0.25 / 3, 1e-6);
  EXPECT_NEAR(integrate(kCases[1], [](double x) { return x * x; }) / integrate(kCases[1], [](double) { return 1.0; }),
              1.0 / 6, 1e-6);
}

TEST(Filter, BoxAndTentWeighEverySampleAlike) {
  for (FilterKind kind : {FilterKind::Box, FilterKind::Tent}) {
    const Filter filter = Filter::make(kind, 1.0f).value();
    for (float u : {0.0f, 0.1f, 0.5f, 0.77f, 0.999f}) EXPECT_EQ(filter.sample(Vec2(u, 1.0f - u)).weight, 1.0f);
  }
}

TEST(Filter, MitchellHasNegativeLobes) {
  const Filter filter = Filter::make(FilterKind::Mitchell, 2.0f).value();
  int negative = 0;
  for (int i = 0; i < 1000; ++i) {
    const FilterSample s = filter.sample(Vec2((float(i) + 0.5f) / 1000.0f, 0.5f));
    if (s.weight < 0.0f) {
      ++negative;
      EXPECT_GT(std::fabs(s.offset.x), 1.0f) << "the cubic is negative only for |2x/r| > 1";
    }
  }
  EXPECT_GT(negative, 0);
}

TEST(Filter, NonPositiveRadiusIsRefused) {
  EXPECT_FALSE(Filter::make(FilterKind::Gaussian, 0.0f).ok());
  EXPECT_FALSE(Filter::make(FilterKind::Box, -1.0f).ok());
  EXPECT_FALSE(Filter::make(FilterKind::Tent, std::nanf("")).ok());
  EXPECT_NE(Filter::make(FilterKind::Mitchell, 0.0f).error().message.find("mitchell"), std::string::npos);
}

}  // namespace
}  // namespace penumbra::test
