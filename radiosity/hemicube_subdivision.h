#pragma once
// The hemicube's subdivision criterion (radiosity.hemicube_subdivide): the
// hemicube gives element i's whole row from its centroid, so its error is
// how much the point-to-patch factor varies across i, which grows with i's
// width w_i relative to the distance at which its nearest patches lie. Per
// element, for every other patch Q with some of it in front of i,
//     D_iQ = max(distance from i's centroid to Q's bounding sphere, R_Q)
// (R_Q that sphere's radius: a patch touching i, or nearer than its own
// size, varies over i on the scale of its size, not of the gap), and
//     U_i = w_i / min_Q D_iQ.
// Elements with U_i above the threshold are split in four (adaptive.h's
// split with its 2:1 rule) until none is, within max_elements. The error of
// the point estimate falls as U_i^2 far away and as U_i near; what it cannot
// cure (pixel aliasing of far, small patches) the resolution must.
#include <cstddef>
#include <vector>

#include "radiosity/mesher.h"

namespace penumbra {

/// U_i for every element (0 where no other patch is in front of it).
std::vector<double> hemicubeUnreliability(const RadiosityMesh& mesh);

struct HemicubeSubdivision {
  std::size_t passes = 0;
  std::size_t added = 0;     // elements the mesh gained
  bool budgetHit = false;    // stopped by maxElements with elements still above the threshold
  double largest = 0.0;      // max U_i of the mesh returned
};

/// Splits elements while some U_i exceeds `threshold`, within `maxElements`.
HemicubeSubdivision subdivideForHemicube(RadiosityMesh& mesh, double threshold, std::size_t maxElements);

}  // namespace penumbra
