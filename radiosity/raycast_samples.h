#pragma once
// The raycast form factors' estimator (radiosity/raycast.cpp says why it is
// built so), apart from tracing: the CPU method asks a Visibility per sample
// pair, the GPU one (radiosity/gpu_form_factors.cpp) generates the same pairs
// from the same seeds, traces their rays in batches, and combines them with
// the same unoccluded value in the same order, so the two differ only where a
// tracer does.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/math.h"
#include "engine/rng.h"
#include "radiosity/element_geometry.h"
#include "radiosity/mesher.h"

namespace penumbra {

/// One sample pair that faces both ways (cos > 0 at both ends): the segment
/// from `from` (on i) to `to` (on j) one visibility ray tests, and its
/// weight in the visible share.
struct RaycastSample {
  DVec3 from;
  DVec3 to;
  double contribution;  // Wallace's disk term cos_i cos_j dA / (pi r^2 + dA), dA = A_j / s
};

class RaycastSampler {
 public:
  /// `mesh` must outlive the sampler.
  RaycastSampler(const RadiosityMesh& mesh, int samplesPerPair, std::uint64_t seed);

  /// Reused buffers of one thread; the receiver points of the last row asked.
  struct Scratch {
    std::vector<DVec3> from, to;
    std::vector<int> order;
    std::size_t pointsOf = SIZE_MAX;
    std::vector<QuadraturePoint> points;
    std::vector<std::uint32_t> near;            // the elements near i, ascending
    std::vector<std::vector<DVec3>> nearEdges;  // their outlines in front of i
    std::vector<QuadraturePoint> nearPoints;
  };

  /// The facing sample pairs of (i, j) in the order the estimator sums them
  /// (empty for j == i and for j wholly behind i's plane), and as the return
  /// value F_ij without occluders: the exact point-to-polygon factor from
  /// the points of i's receiver rule (receiverRule) to j, averaged with their
  /// weights. The stream of random numbers depends on (seed, i, j) only.
  double pairSamples(std::size_t i, std::size_t j, Scratch& scratch, std::vector<RaycastSample>& out) const;

  int samplesPerPair() const { return samples_; }

  /// The points F_ij is integrated at, for row i. Far elements (whose
  /// bounding sphere lies beyond kNearRadii of i's radii from its centroid)
  /// use Gauss points over i, ceil(sqrt(s)) per direction (scratch.points);
  /// the near ones share one composite rule (scratch.nearPoints): cells of
  /// i's parameter square split (along the long side, or both) while a cell
  /// is wider than its centre's distance to a near element's outline in front
  /// of i, worst first, within kMaxCells cells and kMaxDepth levels, with
  /// kCellOrder^2 Gauss points each. Weights sum to 1 in each rule.
  void receiverRule(std::size_t i, Scratch& scratch) const;

  static constexpr int kMaxDepth = 10;
  static constexpr int kMaxCells = 256;
  static constexpr double kNearRadii = 3.0;
  static constexpr int kCellOrder = 3;  // Gauss points per direction on a split cell, at most
  static constexpr int kFarOrder = 3;   // Gauss points per direction for far elements, at most

 private:
  bool straddles(std::size_t j, const Element& ei) const;
  void stratified(std::size_t element, Pcg32& rng, int side, std::vector<int>& order,
                  std::vector<DVec3>& out) const;

  const RadiosityMesh& mesh_;
  int samples_;
  int side_;
  std::uint64_t seed_;
  std::vector<std::vector<DVec3>> polygons_;
};

/// F_ij from the unoccluded value and the visibility of the pair's samples
/// (nonzero = visible): the unoccluded value times the disk-weighted share of
/// visible samples, sum_k c_k v_k / sum_k c_k, in double in sample order,
/// then rounded to float. With no samples, the unoccluded value: nothing was
/// tested. Monotone in each v_k.
float raycastFormFactor(double unoccluded, std::span<const RaycastSample> samples,
                        std::span<const std::uint8_t> visible);

}  // namespace penumbra
