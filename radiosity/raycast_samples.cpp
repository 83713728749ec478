#include "radiosity/raycast_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/rng.h"
#include "radiosity/element_geometry.h"

namespace penumbra {

namespace {
constexpr double kPiD = 3.14159265358979323846;

DVec3 nearestOnSegment(const DVec3& p, const DVec3& a, const DVec3& b) {
  const DVec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? glm::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

/// The point of the outlines nearest p.
DVec3 nearestOnOutlines(const DVec3& p, const std::vector<std::vector<DVec3>>& outlines) {
  DVec3 best(std::numeric_limits<double>::infinity());
  double bestDistance = std::numeric_limits<double>::infinity();
  for (const std::vector<DVec3>& outline : outlines)
    for (std::size_t k = 0; k < outline.size(); ++k) {
      const DVec3 q = nearestOnSegment(p, outline[k], outline[(k + 1) % outline.size()]);
      const double d = glm::length(q - p);
      if (d < bestDistance) {
        bestDistance = d;
        best = q;
      }
    }
  return best;
}

struct Cell {
  double u0, v0, u1, v1;
  int depth;
};
}

RaycastSampler::RaycastSampler(const RadiosityMesh& mesh, int samplesPerPair, std::uint64_t seed)
    : mesh_(mesh),
      samples_(std::max(1, samplesPerPair)),
      side_(std::max(1, int(std::ceil(std::sqrt(double(std::max(1, samplesPerPair))))))),
      seed_(seed) {
  polygons_.reserve(mesh.size());
  for (std::size_t e = 0; e < mesh.size(); ++e) polygons_.push_back(mesh.polygon(e));
}

double RaycastSampler::pairSamples(std::size_t i, std::size_t j, Scratch& scratch,
                                   std::vector<RaycastSample>& out) const {
  out.clear();
  if (j == i) return 0.0;
  const Element& ei = mesh_.elements[i];
  const Element& ej = mesh_.elements[j];
  if (!straddles(j, ei)) return 0.0;
  if (scratch.pointsOf != i) receiverRule(i, scratch);
  const bool near = std::binary_search(scratch.near.begin(), scratch.near.end(), std::uint32_t(j));
  double unoccluded = 0.0;
  for (const QuadraturePoint& q : near ? scratch.nearPoints : scratch.points)
    unoccluded += q.weight * pointToPolygonFormFactor(q.p, ei.normal, polygons_[j], ej.normal);
  const std::size_t s = std::size_t(samples_);
  scratch.from.resize(s);
  scratch.to.resize(s);
  scratch.order.resize(std::size_t(side_) * std::size_t(side_));
  Pcg32 rng(mix64(seed_ ^ mix64(i * 0x9E3779B97F4A7C15ULL + j)), 0x52AD);
  stratified(i, rng, side_, scratch.order, scratch.from);
  stratified(j, rng, side_, scratch.order, scratch.to);
  const double dA = ej.area / double(samples_);
  for (std::size_t k = 0; k < s; ++k) {
    const DVec3 d = scratch.to[k] - scratch.from[k];
    const double r2 = glm::dot(d, d);
    if (r2 <= 0.0) continue;
    const double r = std::sqrt(r2);
    const double cosI = glm::dot(ei.normal, d) / r;
    const double cosJ = -glm::dot(ej.normal, d) / r;
    if (cosI <= 0.0 || cosJ <= 0.0) continue;
    out.push_back({scratch.from[k], scratch.to[k], cosI * cosJ * dA / (kPiD * r2 + dA)});
  }
  return unoccluded;
}

void RaycastSampler::receiverRule(std::size_t i, Scratch& scratch) const {
  const Element& ei = mesh_.elements[i];
  const DVec3& c0 = mesh_.corner(ei, 0);
  const DVec3& c1 = mesh_.corner(ei, 1);
  const DVec3& c2 = mesh_.corner(ei, 2);
  const DVec3& c3 = ei.vertexCount == 4 ? mesh_.corner(ei, 3) : c2;
  const auto at = [&](double u, double v) {
    return (1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2 + (1 - u) * v * c3;
  };
  double radius = 0.0;
  for (std::uint32_t k = 0; k < ei.vertexCount; ++k)
    radius = std::max(radius, glm::length(mesh_.corner(ei, k) - ei.centroid));
  scratch.pointsOf = i;
  scratch.points = elementQuadrature(mesh_, i, std::min(side_, kFarOrder));
  scratch.near.clear();
  scratch.nearEdges.clear();
  for (std::size_t j = 0; j < mesh_.size(); ++j) {
    if (j == i) continue;
    const Element& ej = mesh_.elements[j];
    double rj = 0.0, ahead = 0.0;
    for (std::uint32_t k = 0; k < ej.vertexCount; ++k) {
      rj = std::max(rj, glm::length(mesh_.corner(ej, k) - ej.centroid));
      ahead = std::max(ahead, glm::dot(mesh_.corner(ej, k) - ei.centroid, ei.normal));
    }
    // Coplanar neighbours (the same patch) have no kernel, and their shared edge needs no cells.
    if (ahead <= 1e-9 * radius) continue;
    if (glm::length(ej.centroid - ei.centroid) - rj > kNearRadii * radius) continue;
    std::vector<DVec3> front = clipPolygonToFront(polygons_[j], ei.centroid, ei.normal);
    if (front.size() < 3) continue;
    scratch.near.push_back(std::uint32_t(j));
    scratch.nearEdges.push_back(std::move(front));
  }
  scratch.nearPoints.clear();
  if (scratch.near.empty()) return;

  // Cells of i's parameter square; the one whose width most exceeds its
  // centre's distance to a near outline is split first, within the budget.
  struct Scored {
    Cell cell;
    double excess;  // extent over distance; above 1: split
    double eu, ev;  // the extents along u and v towards the outline
    bool operator<(const Scored& o) const { return excess < o.excess; }
  };
  // A cell's extent that counts is its extent towards the nearest outline
  // (in i's plane): along an edge the kernel varies on a longer scale than
  // across it, so a cell may be up to twice as long along it.
  const auto score = [&](const Cell& c) {
    const double um = 0.5 * (c.u0 + c.u1), vm = 0.5 * (c.v0 + c.v1);
    const DVec3 centre = at(um, vm);
    const DVec3 lu = at(c.u1, vm) - at(c.u0, vm), lv = at(um, c.v1) - at(um, c.v0);
    const DVec3 towards = nearestOnOutlines(centre, scratch.nearEdges) - centre;
    const double distance = glm::length(towards);
    const DVec3 inPlane = towards - glm::dot(towards, ei.normal) * ei.normal;
    const double across = glm::length(inPlane);
    double eu = glm::length(lu), ev = glm::length(lv);
    if (across > 1e-9 * distance) {
      eu = std::abs(glm::dot(lu, inPlane)) / across;
      ev = std::abs(glm::dot(lv, inPlane)) / across;
    }
    const double width = std::max(glm::length(lu + lv), glm::length(lu - lv));
    const double extent = std::max(eu + ev, 0.5 * width);
    const double excess = c.depth >= kMaxDepth ? 0.0 : distance > 0.0 ? extent / distance : 1e300;
    if (eu + ev < 0.5 * width) eu = ev = 1.0;  // the cell's length along the outline decides: split both ways
    return Scored{c, excess, eu, ev};
  };
  std::vector<Scored> heap{score({0.0, 0.0, 1.0, 1.0, 0})};
  while (heap.front().excess > 1.0 && heap.size() + 3 <= std::size_t(kMaxCells)) {
    std::pop_heap(heap.begin(), heap.end());
    const Cell c = heap.back().cell;
    const double lu = heap.back().eu, lv = heap.back().ev;
    heap.pop_back();
    const double um = 0.5 * (c.u0 + c.u1), vm = 0.5 * (c.v0 + c.v1);
    const int d = c.depth + 1;
    std::vector<Cell> children;
    if (lu > 2.0 * lv) children = {{c.u0, c.v0, um, c.v1, d}, {um, c.v0, c.u1, c.v1, d}};
    else if (lv > 2.0 * lu) children = {{c.u0, c.v0, c.u1, vm, d}, {c.u0, vm, c.u1, c.v1, d}};
    else children = {{c.u0, c.v0, um, vm, d}, {um, c.v0, c.u1, vm, d}, {c.u0, vm, um, c.v1, d}, {um, vm, c.u1, c.v1, d}};
    for (const Cell& child : children) {
      heap.push_back(score(child));
      std::push_heap(heap.begin(), heap.end());
    }
  }
  if (heap.size() == 1) {
    scratch.nearPoints = elementQuadrature(mesh_, i, side_);
    return;
  }
  std::vector<double> nodes, weights;
  gaussLegendre01(std::min(side_, kCellOrder), nodes, weights);
  double total = 0.0;
  for (const Scored& s : heap) {
    const Cell& c = s.cell;
    const double du = c.u1 - c.u0, dv = c.v1 - c.v0;
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (std::size_t b = 0; b < nodes.size(); ++b) {
        const double u = c.u0 + du * nodes[a], v = c.v0 + dv * nodes[b];
        const DVec3 ju = (1 - v) * (c1 - c0) + v * (c2 - c3);
        const DVec3 jv = (1 - u) * (c3 - c0) + u * (c2 - c1);
        const double w = weights[a] * weights[b] * du * dv * glm::length(glm::cross(ju, jv));
        scratch.nearPoints.push_back({at(u, v), w});
        total += w;
      }
  }
  for (QuadraturePoint& q : scratch.nearPoints) q.weight /= total;
}

bool RaycastSampler::straddles(std::size_t j, const Element& ei) const {
  const Element& ej = mesh_.elements[j];
  for (std::uint32_t k = 0; k < ej.vertexCount; ++k)
    if (glm::dot(mesh_.corner(ej, k) - ei.centroid, ei.normal) > 0.0) return true;
  return false;
}

/// s points, one per stratum of a side x side grid over the unit square
/// (strata in a shuffled order, so pairs do not line up), mapped onto the element.
void RaycastSampler::stratified(std::size_t element, Pcg32& rng, int side, std::vector<int>& order,
                                std::vector<DVec3>& out) const {
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.nextU32() % k]);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const int cell = order[k];
    const double u = (cell % side + rng.nextFloat()) / side;
    const double v = (cell / side + rng.nextFloat()) / side;
    out[k] = sampleElement(mesh_, element, u, v);
  }
}

float raycastFormFactor(double unoccluded, std::span<const RaycastSample> samples,
                        std::span<const std::uint8_t> visible) {
  double seen = 0.0, all = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    all += samples[k].contribution;
    if (visible[k]) seen += samples[k].contribution;
  }
  return float(all > 0.0 ? unoccluded * (seen / all) : unoccluded);
}

}  // namespace penumbra
