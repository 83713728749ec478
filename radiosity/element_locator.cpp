#include "radiosity/element_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra {
namespace {

std::uint64_t meshKey(std::uint32_t instance, std::uint32_t triangle) {
  return (std::uint64_t(instance) << 32) | triangle;
}

std::uint64_t solidKey(SurfaceKind kind, std::uint32_t object) {
  return (std::uint64_t(kind) << 32) | object;
}

std::uint32_t cellIndex(double value, double origin, double size, std::uint32_t count) {
  const double c = std::floor((value - origin) / size);
  return std::uint32_t(std::clamp(c, 0.0, double(count - 1)));
}

}  // namespace

ElementLocator::ElementLocator(const RadiosityMesh& mesh) : mesh_(&mesh) {
  std::vector<std::vector<std::uint32_t>> cells;
  std::vector<std::vector<std::uint32_t>> solidElements;
  grids_.resize(mesh.patches.size());
  for (std::uint32_t p = 0; p < mesh.patches.size(); ++p) {
    const Patch& patch = mesh.patches[p];
    if (patch.source == PatchSource::Polygon) {
      if (polygonPatch_.size() <= patch.object) polygonPatch_.resize(patch.object + 1, kNone);
      polygonPatch_[patch.object] = p;
    } else if (patch.source == PatchSource::MeshTriangle) {
      meshPatch_.emplace(meshKey(patch.object, patch.triangle), p);
    } else {
      const SurfaceKind kind = patch.source == PatchSource::Shape ? SurfaceKind::Shape : SurfaceKind::Csg;
      const auto [found, added] = solidIndex_.try_emplace(solidKey(kind, patch.object), std::uint32_t(solidElements.size()));
      if (added) solidElements.emplace_back();
      for (std::uint32_t e = patch.firstElement; e < patch.firstElement + patch.elementCount; ++e)
        solidElements[found->second].push_back(e);
    }
    PatchGrid& g = grids_[p];
    g.firstCell = std::uint32_t(cells.size());
    if (patch.elementCount == 0) {
      cells.emplace_back();
      continue;
    }
    const Element& first = mesh.elements[patch.firstElement];
    const DVec3 n = first.normal;
    g.origin = mesh.corner(first, 0);
    DVec3 edge = mesh.corner(first, 1) - g.origin;
    edge -= glm::dot(edge, n) * n;
    g.u = glm::normalize(edge);
    g.w = glm::cross(n, g.u);
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    g.x0 = g.y0 = std::numeric_limits<double>::infinity();
    const auto project = [&](const DVec3& v) { return std::pair{glm::dot(v - g.origin, g.u), glm::dot(v - g.origin, g.w)}; };
    for (std::uint32_t e = patch.firstElement; e < patch.firstElement + patch.elementCount; ++e)
      for (std::uint32_t k = 0; k < mesh.elements[e].vertexCount; ++k) {
        const auto [x, y] = project(mesh.corner(mesh.elements[e], k));
        g.x0 = std::min(g.x0, x), x1 = std::max(x1, x);
        g.y0 = std::min(g.y0, y), y1 = std::max(y1, y);
      }
    const double width = std::max(x1 - g.x0, 1e-12), height = std::max(y1 - g.y0, 1e-12);
    // About one element per cell.
    const double count = patch.elementCount;
    g.nx = std::uint32_t(std::clamp(std::round(std::sqrt(count * width / height)), 1.0, 1024.0));
    g.ny = std::uint32_t(std::clamp(std::round(count / g.nx), 1.0, 1024.0));
    g.cellX = width / g.nx;
    g.cellY = height / g.ny;
    cells.resize(cells.size() + std::size_t(g.nx) * g.ny);
    for (std::uint32_t e = patch.firstElement; e < patch.firstElement + patch.elementCount; ++e) {
      double ex0 = std::numeric_limits<double>::infinity(), ey0 = ex0, ex1 = -ex0, ey1 = -ex0;
      for (std::uint32_t k = 0; k < mesh.elements[e].vertexCount; ++k) {
        const auto [x, y] = project(mesh.corner(mesh.elements[e], k));
        ex0 = std::min(ex0, x), ex1 = std::max(ex1, x);
        ey0 = std::min(ey0, y), ey1 = std::max(ey1, y);
      }
      // Widened a little, so a point on a shared edge finds both elements.
      const double slackX = 1e-6 * g.cellX, slackY = 1e-6 * g.cellY;
      const std::uint32_t cx0 = cellIndex(ex0 - slackX, g.x0, g.cellX, g.nx), cx1 = cellIndex(ex1 + slackX, g.x0, g.cellX, g.nx);
      const std::uint32_t cy0 = cellIndex(ey0 - slackY, g.y0, g.cellY, g.ny), cy1 = cellIndex(ey1 + slackY, g.y0, g.cellY, g.ny);
      for (std::uint32_t cy = cy0; cy <= cy1; ++cy)
        for (std::uint32_t cx = cx0; cx <= cx1; ++cx) cells[g.firstCell + cy * g.nx + cx].push_back(e);
    }
  }
  cellStart_.reserve(cells.size() + 1);
  for (const std::vector<std::uint32_t>& c : cells) {
    cellStart_.push_back(std::uint32_t(cellElements_.size()));
    cellElements_.insert(cellElements_.end(), c.begin(), c.end());
  }
  cellStart_.push_back(std::uint32_t(cellElements_.size()));
  solids_.reserve(solidElements.size());
  for (const std::vector<std::uint32_t>& elements : solidElements) solids_.emplace_back(mesh, elements);
}

std::uint32_t ElementLocator::solidElementAt(const SurfaceHit& hit) const {
  const auto found = solidIndex_.find(solidKey(hit.kind, hit.object));
  if (found == solidIndex_.end()) return kNone;
  const std::uint32_t e = solids_[found->second].nearest(DVec3(hit.p));
  return e == NearestElementIndex::kNone ? kNone : e;
}

std::uint32_t ElementLocator::patchOf(const SurfaceHit& hit) const {
  if (hit.kind == SurfaceKind::Polygon)
    return hit.object < polygonPatch_.size() ? polygonPatch_[hit.object] : kNone;
  if (hit.kind == SurfaceKind::Mesh) {
    const auto found = meshPatch_.find(meshKey(hit.object, hit.primitive));
    return found == meshPatch_.end() ? kNone : found->second;
  }
  const std::uint32_t e = solidElementAt(hit);
  return e == kNone ? kNone : mesh_->elements[e].patch;
}

double ElementLocator::insideDistance(const PatchGrid& g, std::uint32_t element, double x, double y) const {
  const Element& el = mesh_->elements[element];
  double inside = std::numeric_limits<double>::infinity();
  for (std::uint32_t k = 0; k < el.vertexCount; ++k) {
    const DVec3 a = mesh_->corner(el, k) - g.origin, b = mesh_->corner(el, (k + 1) % el.vertexCount) - g.origin;
    const double ax = glm::dot(a, g.u), ay = glm::dot(a, g.w);
    const double ex = glm::dot(b, g.u) - ax, ey = glm::dot(b, g.w) - ay;
    const double length = std::sqrt(ex * ex + ey * ey);
    if (length <= 0.0) continue;
    // Counter-clockwise about the normal is counter-clockwise in (u, w): inside is to the left.
    inside = std::min(inside, (ex * (y - ay) - ey * (x - ax)) / length);
  }
  return inside;
}

std::uint32_t ElementLocator::elementAt(std::uint32_t patch, const DVec3& p) const {
  if (patch >= grids_.size()) return kNone;
  const PatchGrid& g = grids_[patch];
  const Patch& info = mesh_->patches[patch];
  if (info.elementCount == 0) return kNone;
  const double x = glm::dot(p - g.origin, g.u), y = glm::dot(p - g.origin, g.w);
  const std::uint32_t cell = g.firstCell + cellIndex(y, g.y0, g.cellY, g.ny) * g.nx + cellIndex(x, g.x0, g.cellX, g.nx);
  std::uint32_t best = kNone;
  double bestInside = -std::numeric_limits<double>::infinity();
  const auto consider = [&](std::uint32_t e) {
    const double inside = insideDistance(g, e, x, y);
    if (inside > bestInside) bestInside = inside, best = e;
    return inside >= 0.0;
  };
  for (std::uint32_t i = cellStart_[cell]; i < cellStart_[cell + 1]; ++i)
    if (consider(cellElements_[i])) return cellElements_[i];
  if (best != kNone) return best;
  for (std::uint32_t e = info.firstElement; e < info.firstElement + info.elementCount; ++e)
    if (consider(e)) return e;
  return best;
}

std::uint32_t ElementLocator::elementAt(const SurfaceHit& hit) const {
  if (hit.kind == SurfaceKind::Shape || hit.kind == SurfaceKind::Csg) return solidElementAt(hit);
  const std::uint32_t patch = patchOf(hit);
  return patch == kNone ? kNone : elementAt(patch, DVec3(hit.p));
}

}  // namespace penumbra
