#pragma once
// Scenes built in code for the raytrace tests, so they do not depend on the
// scene loader.
#include <string>
#include <vector>

#include "engine/scene.h"

namespace penumbra::test {

inline MaterialId addDiffuse(Scene& scene, const std::string& name, Rgb rho) {
  Material m;
  m.diffuse = rho;
  return scene.addMaterial(name, m);
}

inline MaterialId addEmitter(Scene& scene, const std::string& name, Rgb radiance) {
  Material m;
  m.emission = radiance;
  return scene.addMaterial(name, m);
}

inline void addPolygon(Scene& scene, std::vector<Vec3> vertices, MaterialId material, const std::string& name = "poly") {
  scene.polygons.push_back({std::move(vertices), material, name});
}

inline void addShape(Scene& scene, const Shape& shape, MaterialId material, const Transform& worldFromObject = {},
                     const std::string& name = "shape") {
  scene.shapes.push_back({shape, worldFromObject, material, name});
}

/// The unit square [-0.5, 0.5]^2 in the plane z = 0, counter-clockwise seen from +z.
inline TriangleMesh unitSquareMesh() {
  TriangleMesh mesh;
  mesh.name = "square";
  mesh.positions = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, {-0.5f, 0.5f, 0.0f}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  mesh.padForEmbree();
  return mesh;
}

/// A camera at `eye` looking at `lookAt`, width x height pixels.
inline Camera lookingAt(Vec3 eye, Vec3 lookAt, Vec3 up, float fovDegrees, int width, int height) {
  Camera c;
  c.eye = eye;
  c.lookAt = lookAt;
  c.up = up;
  c.fovY = radians(fovDegrees);
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace penumbra::test
