#include "engine/polynomial_roots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace penumbra {
namespace {

/// Coefficients (ascending) of prod (x - r_i), expanded by hand-rolled multiplication.
std::vector<double> fromRoots(const std::vector<double>& roots) {
  std::vector<double> c{1.0};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= r * c[i];
    }
    c = next;
  }
  return c;
}

TEST(PolynomialRoots, QuarticWithFourRealRoots) {
  const std::vector<double> c = fromRoots({1.0, 2.0, 3.0, 4.0});  // x^4 - 10x^3 + 35x^2 - 50x + 24
  ASSERT_DOUBLE_EQ(c[3], -10.0);
  double roots[4];
  ASSERT_EQ(polynomialRoots<4>(c.data(), 0.0, 5.0, roots), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], i + 1.0, 1e-12);
}

TEST(PolynomialRoots, OnlyRootsInsideTheInterval) {
  const std::vector<double> c = fromRoots({1.0, 2.0, 3.0, 4.0});
  double roots[4];
  ASSERT_EQ(polynomialRoots<4>(c.data(), 1.5, 3.5, roots), 2);
  EXPECT_NEAR(roots[0], 2.0, 1e-12);
  EXPECT_NEAR(roots[1], 3.0, 1e-12);
}

TEST(PolynomialRoots, CloseRootsAreSeparated) {
  const std::vector<double> c = fromRoots({-2.0, 1.0, 1.0 + 1e-6, 5.0});
  double roots[4];
  ASSERT_EQ(polynomialRoots<4>(c.data(), -10.0, 10.0, roots), 4);
  EXPECT_NEAR(roots[0], -2.0, 1e-10);
  EXPECT_NEAR(roots[1], 1.0, 1e-9);
  EXPECT_NEAR(roots[2], 1.0 + 1e-6, 1e-9);
  EXPECT_NEAR(roots[3], 5.0, 1e-10);
}

TEST(PolynomialRoots, NoRealRoots) {
  const double c[5] = {1.0, 0.0, 0.0, 0.0, 1.0};  // x^4 + 1
  double roots[4];
  EXPECT_EQ(polynomialRoots<4>(c, -100.0, 100.0, roots), 0);
}

TEST(PolynomialRoots, WidelyScaledRoots) {
  // Ferrari's formula loses the small root of such a quartic to cancellation.
  const std::vector<double> c = fromRoots({-1e3, 1e-3, 2.0, 1e3});
  double roots[4];
  ASSERT_EQ(polynomialRoots<4>(c.data(), -2e3, 2e3, roots), 4);
  EXPECT_NEAR(roots[0], -1e3, 1e-9);
  EXPECT_NEAR(roots[1], 1e-3, 1e-12);
  EXPECT_NEAR(roots[2], 2.0, 1e-12);
  EXPECT_NEAR(roots[3], 1e3, 1e-9);
}

TEST(PolynomialRoots, Quadratic) {
  const double c[3] = {-2.0, 0.0, 1.0};  // x^2 - 2
  double roots[2];
  ASSERT_EQ(polynomialRoots<2>(c, -5.0, 5.0, roots), 2);
  EXPECT_NEAR(roots[0], -std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(roots[1], std::sqrt(2.0), 1e-14);
}

}  // namespace
}  // namespace penumbra
