#include "radiosity/hemicube_subdivision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radiosity/adaptive.h"

namespace penumbra {
namespace {

struct PatchSphere {
  DVec3 centre{0.0};
  double radius = 0.0;
  std::vector<std::uint32_t> corners;  // vertex ids of its elements
};

std::vector<PatchSphere> patchSpheres(const RadiosityMesh& mesh) {
  std::vector<PatchSphere> spheres(mesh.patches.size());
  std::vector<double> area(mesh.patches.size(), 0.0);
  for (const Element& e : mesh.elements) {
    spheres[e.patch].centre += e.area * e.centroid;
    area[e.patch] += e.area;
    for (std::uint32_t k = 0; k < e.vertexCount; ++k) spheres[e.patch].corners.push_back(e.vertices[k]);
  }
  for (std::size_t p = 0; p < spheres.size(); ++p) {
    PatchSphere& s = spheres[p];
    if (area[p] > 0.0) s.centre /= area[p];
    std::sort(s.corners.begin(), s.corners.end());
    s.corners.erase(std::unique(s.corners.begin(), s.corners.end()), s.corners.end());
    for (std::uint32_t v : s.corners) s.radius = std::max(s.radius, glm::length(mesh.vertices[v] - s.centre));
  }
  return spheres;
}

}  // namespace

std::vector<double> hemicubeUnreliability(const RadiosityMesh& mesh) {
  const std::vector<PatchSphere> spheres = patchSpheres(mesh);
  std::vector<double> u(mesh.size(), 0.0);
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const Element& e = mesh.elements[i];
    double width = 0.0;
    for (std::uint32_t a = 0; a < e.vertexCount; ++a)
      for (std::uint32_t b = a + 1; b < e.vertexCount; ++b)
        width = std::max(width, glm::length(mesh.corner(e, a) - mesh.corner(e, b)));
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t q = 0; q < spheres.size(); ++q) {
      if (q == e.patch) continue;
      const PatchSphere& s = spheres[q];
      bool inFront = false;
      for (std::uint32_t v : s.corners)
        if (glm::dot(mesh.vertices[v] - e.centroid, e.normal) > 1e-9 * width) {
          inFront = true;
          break;
        }
      if (!inFront) continue;
      const double gap = std::max(0.0, glm::length(s.centre - e.centroid) - s.radius);
      nearest = std::min(nearest, std::max(gap, s.radius));
    }
    if (std::isfinite(nearest) && nearest > 0.0) u[i] = width / nearest;
  }
  return u;
}

HemicubeSubdivision subdivideForHemicube(RadiosityMesh& mesh, double threshold, std::size_t maxElements) {
  HemicubeSubdivision report;
  const std::size_t start = mesh.size();
  for (;;) {
    const std::vector<double> u = hemicubeUnreliability(mesh);
    report.largest = u.empty() ? 0.0 : *std::max_element(u.begin(), u.end());
    if (report.largest <= threshold) break;
    const RefineReport r = refineMesh(mesh, u, threshold, maxElements);
    if (r.added == 0) {
      report.budgetHit = true;
      break;
    }
    ++report.passes;
  }
  report.added = mesh.size() - start;
  return report;
}

}  // namespace penumbra
