#pragma once
// The sample pairs of the raycast form factors (radiosity/raycast.cpp states
// the estimator), apart from visibility: the CPU method asks a Visibility per
// pair, the GPU one (radiosity/gpu_form_factors.cpp) generates the same pairs
// from the same seeds, traces their rays in batches, and sums the same
// contributions in the same order, so the two differ only where a tracer does.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/math.h"
#include "engine/rng.h"
#include "radiosity/mesher.h"

namespace penumbra {

/// One sample pair that faces both ways (cos > 0 at both ends): what it adds
/// to F_ij when nothing blocks the segment from `from` (on i) to `to` (on j).
struct RaycastSample {
  DVec3 from;
  DVec3 to;
  double contribution;  // cos_i cos_j dA / (pi r^2 + dA), dA = A_j / s
};

class RaycastSampler {
 public:
  /// `mesh` must outlive the sampler.
  RaycastSampler(const RadiosityMesh& mesh, int samplesPerPair, std::uint64_t seed);

  /// Reused buffers of one thread.
  struct Scratch {
    std::vector<DVec3> from, to;
    std::vector<int> order;
  };

  /// The facing sample pairs of (i, j) in the order the estimator sums them;
  /// empty for j == i and for j wholly behind i's plane. The stream of random
  /// numbers depends on (seed, i, j) only.
  void pairSamples(std::size_t i, std::size_t j, Scratch& scratch, std::vector<RaycastSample>& out) const;

  int samplesPerPair() const { return samples_; }

 private:
  bool straddles(std::size_t j, const Element& ei) const;
  void stratified(std::size_t element, Pcg32& rng, int side, std::vector<int>& order,
                  std::vector<DVec3>& out) const;

  const RadiosityMesh& mesh_;
  int samples_;
  int side_;
  std::uint64_t seed_;
};

/// F_ij from the samples of one pair and their visibility (nonzero = visible),
/// summed in double in sample order, then rounded to float.
float sumVisibleContributions(std::span<const RaycastSample> samples, std::span<const std::uint8_t> visible);

}  // namespace penumbra
