#pragma once
// The dimpled mesh cube shared by the mesh-leaf tests: the cube [0, 1]^3 as a
// CSG mesh leaf minus a sphere centred on its top face. Both surfaces emit a
// colour that names them (red: the mesh's faces, green: the sphere's, which
// the difference turns inside out).
#include "raytrace/test_scenes.h"

namespace penumbra::test {

/// The cube [0, 1]^3, 12 triangles over 8 shared corners, counter-clockwise seen from outside.
inline TriangleMesh unitCubeMesh() {
  TriangleMesh m;
  m.name = "unit cube";
  for (int i = 0; i < 8; ++i) m.positions.push_back(Vec3(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)));
  m.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 4, 6, 0, 6, 2,
               1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3};
  m.padForEmbree();
  return m;
}

/// The dimple: a sphere of radius 0.3 centred on the top face's centre.
inline constexpr float kDimpleRadius = 0.3f;

inline Scene dimpledCube() {
  Scene scene;
  const MaterialId red = addEmitter(scene, "red", Rgb(1, 0, 0));
  const MaterialId green = addEmitter(scene, "green", Rgb(0, 1, 0));
  CsgTree t;
  t.name = "dimpled mesh cube";
  t.addOperation(CsgOp::Difference, {t.addMesh(unitCubeMesh(), {}, red),
                                     t.addShape(Sphere{Vec3(0.5f, 1.0f, 0.5f), kDimpleRadius}, {}, green)});
  scene.csgs.push_back(t);
  return scene;
}

}  // namespace penumbra::test
