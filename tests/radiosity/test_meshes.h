#pragma once
// Small meshes the radiosity tests share, built without a scene file.
#include <vector>

#include "radiosity/mesher.h"
#include "radiosity/system.h"

namespace penumbra::test {

/// The six faces of the unit cube, each facing inwards, split into k x k elements.
inline RadiosityMesh closedCube(int k) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 1.0 / k + 1e-9;
  const std::vector<std::vector<DVec3>> faces{
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},  // z = 0, facing +z
      {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}},  // z = 1, facing -z
      {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}},  // y = 0, facing +y
      {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}},  // y = 1, facing -y
      {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}},  // x = 0, facing +x
      {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}},  // x = 1, facing -x
  };
  for (std::size_t f = 0; f < faces.size(); ++f) addPolygonPatch(mesh, faces[f], 0, std::uint32_t(f), limits);
  return mesh;
}

/// Every element with the same rho and E.
inline RadiositySystem uniformSystem(const RadiosityMesh& mesh, double rho, double e) {
  RadiositySystem s;
  for (const Element& el : mesh.elements) {
    s.area.push_back(el.area);
    s.reflectance.push_back(DVec3(rho));
    s.emission.push_back(DVec3(e));
  }
  return s;
}

}  // namespace penumbra::test
