#pragma once
// Adaptive subdivision: solve, split the elements whose radiosity differs
// from a neighbour's by more than a threshold, solve again, within a budget
// of passes and elements. Shadow edges and the corners near the light get
// small elements; flat regions keep large ones.
//
// Splitting: a quad into four by its edge midpoints and its centre, a
// triangle into four by its edge midpoints. Edge midpoints are shared
// (keyed by the edge's two vertex ids), so two split neighbours meet
// vertex to vertex. A split element next to an unsplit one leaves a
// T-junction: the midpoint lies on the unsplit neighbour's edge. Geometry has
// no crack there (the midpoint is on that edge exactly); the shading would
// have one, so the display snaps each such hanging vertex to the average of
// its edge's ends (snapHangingVertices), which makes the Gouraud surface
// continuous. A 2:1 rule keeps this one level deep: before an element whose
// edge is half of a coarser neighbour's edge is split, that neighbour is
// split too ("forced" splits, counted apart), so every edge carries at most
// one hanging vertex and its ends are real corners of the coarse element.
//
// Neighbours are elements sharing a vertex (inside a patch, or across the
// triangles of one mesh): creases between patches are not compared, since
// the display keeps them sharp anyway.
#include <cstddef>
#include <span>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "radiosity/mesher.h"
#include "radiosity/pipeline.h"

namespace penumbra {

/// Per element, the largest |Y(B_i) - Y(B_j)| over the elements j sharing a
/// vertex with i, where Y is the luminance (Rec. 709 weights) of an RGB radiosity.
std::vector<double> neighbourContrast(const RadiosityMesh& mesh, std::span<const DVec3> radiosity);

/// The area-weighted mean luminance of B over the elements that emit nothing:
/// the scale the threshold is relative to (so it does not depend on units or light power).
double meanReflectedLuminance(const RadiositySystem& system, std::span<const DVec3> radiosity);

struct RefineReport {
  std::size_t candidates = 0;  // elements whose contrast exceeded the limit
  std::size_t split = 0;       // elements split, forced ones included
  std::size_t forced = 0;      // split only to keep the 2:1 rule
  std::size_t added = 0;       // elements the mesh gained (3 per split)
};

/// Splits every element whose contrast exceeds `limit`, largest first, with
/// the neighbours the 2:1 rule needs, as long as the mesh stays within
/// `maxElements`. Element ids are renumbered in patch order; patches keep
/// their ids and areas.
RefineReport refineMesh(RadiosityMesh& mesh, std::span<const double> contrast, double limit, std::size_t maxElements);

/// Splits the given elements (and the neighbours the 2:1 rule needs); for tests and tools.
RefineReport splitElements(RadiosityMesh& mesh, std::span<const std::uint32_t> elements);

/// Replaces the value at every hanging vertex (a midpoint of an edge that an
/// element still has whole, or of a part of such an edge) by the mean of the
/// edge's ends, coarse to fine.
void snapHangingVertices(const RadiosityMesh& mesh, std::vector<DVec3>& vertexValues);

/// solveRadiosity with options.settings.adaptiveThreshold > 0: meshes the
/// scene, then solves and refines up to settings.adaptivePasses times.
/// stats gain adaptive.passes, adaptive.pass<k>.added / .forced / .elements
/// and adaptive.seconds; each pass is logged.
Result<RadiosityResult> solveRadiosityAdaptive(const Scene& scene, const RadiosityOptions& options,
                                               Diagnostics& diagnostics);

}  // namespace penumbra
