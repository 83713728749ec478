#pragma once
// How two raycast form-factor matrices made from the same samples (CPU with
// Embree's visibility, GPU with our traversal's) agree, with the differences
// traced back to their rays: an entry that differs is explained when the
// double-precision arbiter (validation/exact_reference.h) finds rays in its pair
// that pass within float rounding of an edge, so that either tracer's answer
// is one exact arithmetic allows, and the entry lies within what those rays
// could give. That separates rounding at edges from a wrong answer.
#include <cstddef>

#include "engine/scene.h"
#include "radiosity/form_factors.h"
#include "radiosity/mesher.h"

namespace penumbra {

struct FormFactorAgreement {
  std::size_t entries = 0;
  std::size_t differing = 0;        // |a - b| > tolerance
  double largestDifference = 0.0;
  std::size_t explained = 0;        // differing, and b within exact visibility's bounds
  std::size_t referenceOutside = 0; // differing, and a outside them (the reference tracer's error)
  std::size_t unexplained = 0;      // differing, and b outside them: the candidate's error
  double largestUnexplained = 0.0;

  bool acceptable() const { return unexplained == 0; }
};

/// Compares the reference `a` with the candidate `b`, both by the raycast
/// method with options.raycastSamples and options.seed on `mesh` of `scene`.
FormFactorAgreement compareRaycastFormFactors(const Scene& scene, const RadiosityMesh& mesh,
                                              const FormFactorOptions& options, const FormFactorMatrix& a,
                                              const FormFactorMatrix& b, double tolerance = 1e-6);

}  // namespace penumbra
