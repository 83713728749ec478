#pragma once
// The part of each element that is open surface. A regular grid of elements
// ignores what stands on a surface: an element of the floor straddling a
// block's footprint is partly inside the block, one of the ceiling partly
// behind a light hung just below it. A constant element averages its
// radiosity over all of its area, so such an element holds its lit part's
// radiosity diluted by the buried share, and then sends that diluted value
// out of its open part only (rays from the buried points end on back faces):
// its open part's power is cut by the open fraction twice over, a leak that
// shrinks only with the element size (measured in the Cornell box closed by a
// black window, before and after this restriction: bench/radiosity.md).
//
// The cure keeps the element but makes its unknown the radiosity of its open
// part: with f_i the open fraction, the area A_i becomes f_i A_i and row i of F
// becomes F_ij / f_i (the mean over the open points instead of all of them).
// Reciprocity (f_i A_i)(F_ij / f_i) = A_j F_ji still holds, so the power
// balance and every solver are unchanged, and a closed furnace with a block on
// its floor again has B = E / (1 - rho) on every element that has an open part.
// Where the strata find less of an element open than the row's own quadrature
// did, F_ij / f_i would sum above 1; the divisor then stops at the row sum.
//
// Only for the methods whose rows average over element i (analytic, raycast);
// the hemicube's row is a point estimate at i's centroid, which a buried share
// does not dilute.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "radiosity/form_factors.h"
#include "radiosity/mesher.h"

namespace penumbra {

class EmbreeScene;

/// Per element, the share of its area from which the front hemisphere is not
/// closed by back faces: of kOpenAreaPoints stratified points, those from
/// which at least one of kOpenAreaRays cosine-distributed rays (lifted by
/// `margin` along the normal) meets a front face or leaves the scene. A point
/// under a one-sided canopy still sees past its edges and counts as open.
inline constexpr int kOpenAreaPoints = 64;  // 8 x 8 strata per element
inline constexpr int kOpenAreaRays = 16;    // 4 x 4 strata per point
/// `elementsDone` (when set) hears of every element once, from the worker threads.
std::vector<double> openFractions(const RadiosityMesh& mesh, const EmbreeScene& embree, double margin,
                                  std::uint64_t seed, const WorkDone& elementsDone = {});

/// Per element, the share of its open part's view that ends on surfaces'
/// fronts: of 4 x 4 stratified points, those from which not every one of
/// 4 x 4 cosine-distributed rays meets a back face, the share of their rays
/// that meet a front face (1 for an element with no open point). In a
/// closed scene 1; what a row of F sums to, as these rays estimate it.
std::vector<double> closedFractions(const RadiosityMesh& mesh, const EmbreeScene& embree, double margin,
                                    std::uint64_t seed);

/// Row i divided by d = min(1, max(f_i, sum_j F_ij)), returned: by the open
/// fraction, except that a row is not raised above a sum of 1 (where the
/// row's own quadrature saw more of the element open than the strata did);
/// zero when f_i = 0.
double restrictRowToOpenArea(std::span<float> row, double openFraction);

/// Every row of a dense F divided as above and area[i] multiplied by the same
/// d_i, so A_i F_ij stays as it was: F stays reciprocal, the power balance
/// exact. The columns of wholly buried elements (f_j = 0) are zeroed too.
void restrictToOpenArea(FormFactorMatrix& f, std::span<const double> openFraction, std::span<double> area);

/// For rows computed one at a time (progressive refinement on demand), wholly
/// buried elements' entries zeroed as in the dense case: the
/// areas must be multiplied by f_i up front, so a row held at a sum of 1 is
/// reciprocal only approximately. `openFraction` must outlive the method.
std::unique_ptr<FormFactorMethod> restrictToOpenArea(std::unique_ptr<FormFactorMethod> method,
                                                     std::span<const double> openFraction);

}  // namespace penumbra
