#include "radiosity/solve_status.h"

#include <gtest/gtest.h>

#include <limits>

namespace penumbra {
namespace {

constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

TEST(SolveStatus, IterationAndResidualAgainstTheTolerance) {
  EXPECT_EQ(formatSolveStatus({37, 3.2e-5, kNotApplicable, 1.5}, 1e-4, false), "iteration 37, residual 3.2e-05 -> 1e-04");
  EXPECT_EQ(formatSolveStatus({0, 1.0, kNotApplicable, 0.0}, 2.5e-9, false), "iteration 0, residual 1e+00 -> 2.5e-09");
}

TEST(SolveStatus, SouthwellShowsTheUnshotShareAndABoundSaysSo) {
  EXPECT_EQ(formatSolveStatus({3, 4.6e-4, 0.00874, 0.2}, 1e-4, false),
            "iteration 3, residual 4.6e-04 -> 1e-04, unshot 0.874%");
  EXPECT_EQ(formatSolveStatus({0, 0.71, 1.0, 0.0}, 1e-4, true), "iteration 0, residual bound 7.1e-01 -> 1e-04, unshot 100%");
}

}  // namespace
}  // namespace penumbra
