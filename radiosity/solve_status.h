#pragma once
// What a running solve shows of itself on a terminal (the pipeline's status
// line, engine/status_line.h): where it is against where it stops.
#include <string>

#include "radiosity/solver.h"

namespace penumbra {

/// "iteration 37, residual 3.2e-05 -> 1e-04"; Southwell adds the unshot
/// share, "..., unshot 0.81%", and a residual that is only an upper bound
/// (rows on demand) reads "residual bound ...".
std::string formatSolveStatus(const IterationReport& report, double tolerance, bool residualIsBound);

}  // namespace penumbra
