#pragma once
// The exact form factor between two planar convex polygons that see each
// other unoccluded, by Stokes' theorem applied twice (Mitalas and Stephenson;
// Sparrow): the area integral of cos_i cos_j / (pi r^2) becomes a double
// contour integral,
//     A_i F_ij = 1/(2 pi) | sum_{p in edges i} sum_{q in edges j} (e_p . e_q) L_pq |,
//     L_pq = integral over edge p, integral over edge q of ln r (arc length),
// with e_p, e_q unit edge directions. Perpendicular edges contribute nothing.
// L_pq is computed with its inner integral in closed form, which leaves an
// outer integrand that is continuous even where the edges touch (a shared
// vertex or edge: the log singularity is integrated analytically), and:
//   - parallel edges (collinear and shared edges included): the outer
//     integral in closed form too;
//   - other edges: adaptive Gauss-Kronrod (7/15) over the outer edge, first
//     split where it passes closest to the other edge's line and to its ends,
//     the only places the integrand is not smooth.
// Coordinates are translated and scaled to the pair's size first: adding a
// constant to ln r changes no total (each closed contour's edges sum to 0),
// and the scaling keeps the terms that cancel small.
#include <span>

#include "engine/math.h"

namespace penumbra {

/// The integral over the segment [p0, p1] and the segment [q0, q1] of ln|x - y|
/// with respect to arc length on both (in the caller's length unit).
double segmentLogIntegral(const DVec3& p0, const DVec3& p1, const DVec3& q0, const DVec3& q1);

/// A_i F_ij for polygons i and j (convex, planar, with unit normals ni, nj,
/// either orientation) with nothing between them: the parts of each behind the
/// other's plane are clipped off first, so that the cosines are never
/// negative. Symmetric in i and j. 0 when nothing is left.
double polygonFormFactorArea(std::span<const DVec3> i, const DVec3& ni, std::span<const DVec3> j, const DVec3& nj);

}  // namespace penumbra
