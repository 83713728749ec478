#pragma once
// The dense form-factor matrix is n^2 floats: 1 GiB at n = 16384, 16 GiB at
// 65536. Its size is checked against the memory available before it is
// allocated, so a run too large for the machine stops with a message that
// says what it needs and what to change, instead of being killed.
#include <cstddef>

#include "engine/status.h"
#include "engine/system_memory.h"

namespace penumbra {

/// Whether a dense F for n elements fits in `fraction` of `availableBytes`.
/// The Error says how much F needs, how much there is, and the two ways out:
/// larger elements (max_element_area), --solver southwell, which computes
/// one row of F at a time in O(n) memory, or --solver hierarchical (no F).
Status checkDenseFormFactorsFit(std::size_t n, double availableBytes, double fraction = 0.8);

/// Bytes per second at which all threads together stream-read a buffer of
/// `bytes` floats (the best of a few passes): the bound a Jacobi sweep over a
/// dense F, which reads every entry once, can at best reach.
double measureReadBandwidth(std::size_t bytes);

}  // namespace penumbra
