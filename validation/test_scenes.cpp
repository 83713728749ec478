#include "validation/test_scenes.h"

#include <cmath>

#include "engine/rng.h"

namespace penumbra::cuda {

namespace {

Scene sceneWithMesh(TriangleMesh mesh) {
  Scene scene;
  const MaterialId material = scene.addMaterial("white", Material{});
  mesh.padForEmbree();
  scene.meshes.push_back(std::move(mesh));
  scene.meshInstances.push_back({0, Transform(), material, "generated"});
  scene.camera.eye = Vec3(0.3f, 0.4f, 3.5f);
  scene.camera.lookAt = Vec3(0.0f);
  return scene;
}

}  // namespace

Scene makeTriangleSoupScene(std::size_t count, std::uint64_t seed) {
  Pcg32 rng(seed, 7);
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * rng.nextFloat(); };
  TriangleMesh mesh;
  mesh.name = "soup";
  mesh.smoothShading = false;
  for (std::size_t t = 0; t < count; ++t) {
    const Vec3 center(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    // Log-uniform sizes: most triangles small, a few spanning much of the box.
    const float size = 0.002f * std::pow(250.0f, rng.nextFloat());
    for (int k = 0; k < 3; ++k) {
      mesh.positions.push_back(center + size * Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)));
      mesh.indices.push_back(std::uint32_t(3 * t + std::size_t(k)));
    }
  }
  return sceneWithMesh(std::move(mesh));
}

Scene makeBumpySphereScene(std::size_t minTriangles) {
  // rows * columns * 2 triangles, with columns = 2 rows.
  const int rows = std::max(4, int(std::ceil(std::sqrt(double(minTriangles) / 4.0))));
  const int columns = 2 * rows;
  TriangleMesh mesh;
  mesh.name = "bumpy sphere";
  mesh.smoothShading = false;
  constexpr float kPi = 3.14159265358979f;
  for (int i = 0; i <= rows; ++i) {
    const float theta = kPi * float(i) / float(rows);
    for (int j = 0; j <= columns; ++j) {
      const float phi = 2.0f * kPi * float(j % columns) / float(columns);  // the seam shares its vertices
      const Vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      const float bump = 1.0f + 0.08f * std::sin(7.0f * n.x + 1.0f) * std::sin(9.0f * n.y) * std::sin(5.0f * n.z + 2.0f);
      mesh.positions.push_back(bump * n);
    }
  }
  auto vertex = [&](int i, int j) { return std::uint32_t(i * (columns + 1) + j); };
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      const std::uint32_t a = vertex(i, j), b = vertex(i, j + 1), c = vertex(i + 1, j), d = vertex(i + 1, j + 1);
      mesh.indices.insert(mesh.indices.end(), {a, b, c, b, d, c});
    }
  }
  return sceneWithMesh(std::move(mesh));
}

}  // namespace penumbra::cuda
