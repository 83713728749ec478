#include "radiosity/nearest_element.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra {
namespace {

constexpr int kMaxCellsPerAxis = 64;

double distanceToSegment(const DVec3& p, const DVec3& a, const DVec3& b) {
  const DVec3 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

}  // namespace

double distanceToElement(const RadiosityMesh& mesh, std::uint32_t element, const DVec3& p) {
  const Element& el = mesh.elements[element];
  const DVec3& n = el.normal;
  const double height = glm::dot(p - mesh.corner(el, 0), n);
  const DVec3 q = p - height * n;  // p projected onto the element's plane
  bool inside = true;
  double edge = std::numeric_limits<double>::infinity();
  for (std::uint32_t k = 0; k < el.vertexCount; ++k) {
    const DVec3& a = mesh.corner(el, k);
    const DVec3& b = mesh.corner(el, (k + 1) % el.vertexCount);
    // Counter-clockwise about n: inside is to the left of every edge.
    if (glm::dot(glm::cross(b - a, q - a), n) < 0.0) inside = false;
    edge = std::min(edge, distanceToSegment(p, a, b));
  }
  return inside ? std::abs(height) : edge;
}

NearestElementIndex::NearestElementIndex(const RadiosityMesh& mesh, std::span<const std::uint32_t> elements)
    : mesh_(&mesh) {
  if (elements.empty()) {
    cellStart_ = {0, 0};
    return;
  }
  DVec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const std::uint32_t e : elements)
    for (std::uint32_t k = 0; k < mesh.elements[e].vertexCount; ++k) {
      lo = glm::min(lo, mesh.corner(mesh.elements[e], k));
      hi = glm::max(hi, mesh.corner(mesh.elements[e], k));
    }
  const DVec3 extent = hi - lo;
  const double largest = std::max({extent.x, extent.y, extent.z, 1e-12});
  // About one element per cell over the box's volume, but no flat cells: a
  // solid's box is seldom thin, and a thin one just gets one layer of cells.
  const double minimum = largest / kMaxCellsPerAxis;
  const DVec3 padded = glm::max(extent, DVec3(minimum));
  const double size =
      std::max(std::cbrt(padded.x * padded.y * padded.z / double(elements.size())), minimum);
  for (int a = 0; a < 3; ++a) {
    counts_[a] = std::clamp(int(std::ceil(padded[a] / size)), 1, kMaxCellsPerAxis);
    cell_[a] = padded[a] / counts_[a];
  }
  origin_ = lo - 0.5 * (padded - extent);
  smallestCell_ = std::min({cell_.x, cell_.y, cell_.z});

  const std::size_t cellCount = std::size_t(counts_[0]) * counts_[1] * counts_[2];
  std::vector<std::vector<std::uint32_t>> cells(cellCount);
  for (const std::uint32_t e : elements) {
    DVec3 elo(std::numeric_limits<double>::infinity()), ehi(-std::numeric_limits<double>::infinity());
    for (std::uint32_t k = 0; k < mesh.elements[e].vertexCount; ++k) {
      elo = glm::min(elo, mesh.corner(mesh.elements[e], k));
      ehi = glm::max(ehi, mesh.corner(mesh.elements[e], k));
    }
    // Widened a little, so an element whose face lies on a cell boundary is in both cells.
    const std::array<int, 3> c0 = cellOf(elo - 1e-6 * cell_), c1 = cellOf(ehi + 1e-6 * cell_);
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x)
          cells[(std::size_t(z) * counts_[1] + y) * counts_[0] + x].push_back(e);
  }
  cellStart_.reserve(cells.size() + 1);
  for (const std::vector<std::uint32_t>& c : cells) {
    cellStart_.push_back(std::uint32_t(cellElements_.size()));
    cellElements_.insert(cellElements_.end(), c.begin(), c.end());
  }
  cellStart_.push_back(std::uint32_t(cellElements_.size()));
}

std::array<int, 3> NearestElementIndex::cellOf(const DVec3& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double i = std::floor((p[a] - origin_[a]) / cell_[a]);
    c[a] = int(std::clamp(i, 0.0, double(counts_[a] - 1)));
  }
  return c;
}

std::uint32_t NearestElementIndex::nearest(const DVec3& p) const {
  if (cellElements_.empty()) return kNone;
  const std::array<int, 3> centre = cellOf(p);
  std::uint32_t best = kNone;
  double bestDistance = std::numeric_limits<double>::infinity();
  const auto visit = [&](int x, int y, int z) {
    const std::size_t cell = (std::size_t(z) * counts_[1] + y) * counts_[0] + x;
    for (std::uint32_t i = cellStart_[cell]; i < cellStart_[cell + 1]; ++i) {
      const std::uint32_t e = cellElements_[i];
      const double d = distanceToElement(*mesh_, e, p);
      if (d < bestDistance || (d == bestDistance && e < best)) bestDistance = d, best = e;
    }
  };
  const int rings = std::max({counts_[0], counts_[1], counts_[2]});
  for (int r = 0; r < rings; ++r) {
    // The cells of ring r: Chebyshev distance r from the centre cell.
    for (int z = std::max(centre[2] - r, 0); z <= std::min(centre[2] + r, counts_[2] - 1); ++z)
      for (int y = std::max(centre[1] - r, 0); y <= std::min(centre[1] + r, counts_[1] - 1); ++y) {
        const bool face = std::abs(z - centre[2]) == r || std::abs(y - centre[1]) == r;
        for (int x = std::max(centre[0] - r, 0); x <= std::min(centre[0] + r, counts_[0] - 1); ++x)
          if (face || std::abs(x - centre[0]) == r) visit(x, y, z);
      }
    // A cell of ring r + 1 is at least r whole cells from p (p clamped into
    // the grid lies in the centre cell, and clamping only brings it nearer).
    if (bestDistance <= r * smallestCell_) break;
  }
  return best;
}

}  // namespace penumbra
