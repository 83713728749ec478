#pragma once
// The data of EmbreeScene's analytic shapes (embree_shapes.cpp); apart from
// embree_scene.h so that only the files that build and read it see its
// layout, yet EmbreeScene (which owns it) can destroy it. Spheres under a
// similarity are Embree's own sphere primitives (raytrace/native_spheres.h);
// the other shapes are one user geometry.
#include <cstdint>
#include <vector>

#include "raytrace/embree_scene.h"

namespace penumbra {

struct UserGeometryHit;

/// The shapes copied into flat arrays the callbacks read (the Scene's records
/// also hold names, which would spread the hot data over more cache lines).
/// A user geometry in the sense of embree_user_geometry.h, whose primitive i
/// is Scene::shapes[userShape[i]].
struct EmbreeScene::ShapeGeometry {
  std::vector<Shape> shapes;  // object space
  std::vector<Transform> worldFromObject;
  std::vector<Transform> objectFromWorld;
  std::vector<Bounds3> worldBounds;
  std::vector<std::uint8_t> identity;  // 1 where worldFromObject is the identity
  std::vector<std::uint32_t> userShape;

  /// The native spheres: primitive i of geometry nativeGeometry is the
  /// world-space sphere nativeSpheres[i], Scene::shapes[nativeShape[i]].
  std::vector<Sphere> nativeSpheres;
  std::vector<std::uint32_t> nativeShape;
  std::uint32_t nativeGeometry = RayHit::kNone;

  unsigned primitiveCount() const { return unsigned(shapes.size()); }
  Bounds3 primitiveBounds(unsigned prim) const { return worldBounds[prim]; }
  bool intersect(unsigned prim, const Ray& ray, UserGeometryHit& hit) const;
  bool occluded(unsigned prim, const Ray& ray) const;

  std::size_t bytes() const {
    return shapes.capacity() * sizeof(Shape) + 2 * worldFromObject.capacity() * sizeof(Transform) +
           worldBounds.capacity() * sizeof(Bounds3) + identity.capacity() +
           userShape.capacity() * sizeof(std::uint32_t) + nativeSpheres.capacity() * sizeof(Sphere) +
           nativeShape.capacity() * sizeof(std::uint32_t);
  }
};

}  // namespace penumbra
