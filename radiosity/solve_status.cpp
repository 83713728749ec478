#include "radiosity/solve_status.h"

#include <fmt/format.h>

#include <cmath>

namespace penumbra {
namespace {

/// Two significant digits in scientific notation, without a trailing ".0":
/// "3.2e-05", "1e-04", so a residual and its tolerance read alike.
std::string scientific(double value) {
  std::string text = fmt::format("{:.1e}", value);
  const std::size_t zero = text.find(".0e");
  if (zero != std::string::npos) text.erase(zero, 2);
  return text;
}

}  // namespace

std::string formatSolveStatus(const IterationReport& report, double tolerance, bool residualIsBound) {
  std::string status = fmt::format("iteration {}, residual {}{} -> {}", report.iteration, residualIsBound ? "bound " : "",
                                   scientific(report.residual), scientific(tolerance));
  if (!std::isnan(report.unshot)) status += fmt::format(", unshot {:.3g}%", 100.0 * report.unshot);
  return status;
}

}  // namespace penumbra
