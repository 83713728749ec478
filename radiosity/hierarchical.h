#pragma once
// Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991) with
// clustering (Smits, Arvo and Greenberg 1994; Sillion 1995): B = E + rho F B
// (system.h) solved without F. Transport is a set of links between nodes of
// the hierarchy (hierarchy.h): a link (i <- j) carries K_ij B_j of
// irradiance to node i, K_ij standing for the area-averaged form factor from
// i to j. Memory is O(nodes + links).
//
// Refinement (BF): starting from the root cluster's link to itself (a
// cluster's self-link always opens into its children's pairs), a link is
// split while
//     max(rho_i) * max(B_j) * Fbound_ij  >  epsilon * Bref
// and one of its ends can be split; the end with the larger bounding sphere
// is. A cluster whose bounding sphere is no larger than the element floor
// (half the floor's edge, or a thousandth of the scene without a floor) is
// not opened for a link to another node: it stands for its members, as an
// element at the floor does (its link to itself still opens); nor is a
// node, cluster or element, whose area is no more than a quarter of a floor
// element's (slivers: their spheres are as large as they are long). At most
// `maxLinks` new links are made per pass; past that, refinement stops and
// the solution carries a warning. Bref is the emitted power spread over the whole area (sum A E / sum A),
// so epsilon is relative and unitless. Fbound is an upper bound on the
// unoccluded form factor: min(1, A_j / A_i, G_j cos_i / (pi d^2)), with d the gap
// between the two bounding spheres, cos_i bounded over the spheres' spread,
// and G_j the source's projected area (A_j cos_j for an element, an upper
// bound from the members' normals for a cluster: Hierarchy::projectedArea).
// Pairs that face away from each other get no link.
//
// A link's K: between two elements, the exact point-to-polygon factor
// (element_geometry.h) averaged over Gauss points of the receiver; with a
// cluster at either end, G_j c_i / (pi r^2 + G_j) between the centroids
// (c_i: the receiver element's cosine, or a receiver cluster's projected area
// over its area). Both are multiplied by the fraction of `visibilityRays`
// rays between random points of the two ends that nothing blocks.
//
// Energy: a cluster's projected area is estimated from above, so cluster
// links may send out more than leaves a node. A leaf's row sum (what
// fraction of its power all links from it and from its ancestors carry) is
// summed over the links, and what the leaf sends into cluster links is
// scaled to bring it to 1 where it is over 1 (no leaf sends more than it
// has), or, given the elements' closed fractions (the share of their view
// that ends on surfaces), to that, up as well as down: then a closed scene
// absorbs what it emits.
//
// Solve: Jacobi over the links (gather K B at every node), then push-pull
// (irradiance pushed down to the leaves, B = E + rho H there, area-weighted
// means pulled up), until the relative residual, area-weighted over the
// leaves, ||B' - B||_A / ||B'||_A, falls below the tolerance; then the links
// are re-refined with the new B and the solve goes on, until a refinement
// pass changes no link or `passes` passes are done. Report rows number the
// iterations of all passes in order.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/status.h"
#include "radiosity/form_factors.h"
#include "radiosity/hierarchy.h"
#include "radiosity/mesher.h"
#include "radiosity/solver.h"
#include "radiosity/system.h"

namespace penumbra {

/// Where a hierarchical solve stands, to continue it (radiosity/checkpoint.h).
/// The links are not kept: refinement and every K depend only on the roots,
/// the options and B of every node when each pass refines, so a continued
/// solve rebuilds each pass's links from the B the pass before it ended with
/// (without iterating it again) and checks the rebuilt hierarchy's shape.
struct HierarchicalState {
  /// B per node after each pass's iterations; the last entry is where the
  /// last pass stands (finished when `lastPassDone`).
  std::vector<std::vector<DVec3>> passes;
  bool lastPassDone = false;
  /// A hash of the node and link counts of every pass so far.
  std::uint64_t shape = 0;
  /// What every node gathered in the last iteration (the leaves' irradiance).
  std::vector<DVec3> irradiance;
  int iteration = 0;  // the iterations of all passes so far
  double seconds = 0.0;
  std::vector<IterationReport> reports;
};

struct HierarchicalOptions {
  double epsilon = 0.005;   // the BF oracle's tolerance, relative to Bref
  int passes = 6;           // refine-and-solve passes at most
  int visibilityRays = 16;  // per link; 0 or no visibility: unoccluded
  ElementFloor floor;
  /// New links per refinement pass at most (12 bytes each): refinement
  /// stops opening links there, and the solution says so in `warnings`.
  std::size_t maxLinks = 150'000'000;
  const Visibility* visibility = nullptr;
  std::uint64_t seed = 1;
  SolveOptions solve;
  /// The open fraction of each element of a mesh (radiosity/open_area.h);
  /// unset: every element is wholly open. With it, an element's unknown is
  /// its open part's radiosity, as on the dense path: it sends
  /// E + (B - E) / f from its open part, since its rays from buried points are
  /// blocked already, and the leaves' B and areas are given for the open part.
  std::function<std::vector<double>(const RadiosityMesh&)> openFractions;
  /// Continue from here instead of B = E; a rebuilt hierarchy of another
  /// shape is an Error.
  const HierarchicalState* start = nullptr;
  /// Called after every iteration with the state (checkpoints are taken
  /// there); set, the solution carries the final state too.
  std::function<void(const HierarchicalState&)> onState;
  /// The share of each element's open view that ends on surfaces' fronts
  /// (radiosity/open_area.h, closedFractions): what its row sums to. Unset:
  /// unknown, and rows are only kept from summing over 1. With it, each
  /// leaf's row is brought to it (hierarchical.cpp, normaliseRows).
  std::function<std::vector<double>(const RadiosityMesh&)> closedFractions;
  /// Told what refinement is doing ("pass 2: refining, 15234 links"), from the calling thread.
  std::function<void(const std::string&)> onStatus;
};

struct HierarchicalSolution {
  RadiosityMesh mesh;      // the leaves (Hierarchy::leafMesh)
  RadiositySystem system;  // of the leaves
  Solution solution;       // B per leaf
  std::vector<DVec3> irradiance;  // H per leaf: everything its links and its ancestors' gather
  /// H_ind per leaf: the part of H that has left a surface by reflection
  /// (H less what the links carry straight from emitters), the hybrid's
  /// indirect light (render_integrators.h).
  std::vector<DVec3> indirectIrradiance;
  std::vector<double> openFraction;  // per leaf; empty without HierarchicalOptions::openFractions
  std::size_t links = 0;
  std::size_t nodes = 0;
  std::size_t clusterLinks = 0;  // links with a cluster at either end
  int passes = 0;
  std::uint64_t rays = 0;
  double refineSeconds = 0.0;  // choosing links
  double linkSeconds = 0.0;    // their K and visibility
  double solveSeconds = 0.0;
  std::size_t bytes = 0;       // the hierarchy and the links at their largest
  /// The largest row sum of a leaf over the links as estimated, before
  /// they are scaled to send out no more than 1 (hierarchical.cpp, normaliseRows).
  double largestRowSum = 0.0;
  std::vector<std::string> warnings;  // e.g. refinement stopped at maxLinks
  /// The state it ended in, when HierarchicalOptions::onState is set.
  std::optional<HierarchicalState> state;
};

/// Solves over `roots` (the mesher's elements: each becomes a quadtree root)
/// with rho and E from `system`.
Result<HierarchicalSolution> solveHierarchical(const RadiosityMesh& roots, const RadiositySystem& system,
                                               const HierarchicalOptions& options);

}  // namespace penumbra
