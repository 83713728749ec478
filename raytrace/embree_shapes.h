#pragma once
// The data of EmbreeScene's analytic-shape user geometry (embree_shapes.cpp);
// apart from embree_scene.h so that only the two files that build and read
// it see its layout, yet EmbreeScene (which owns it) can destroy it.
#include <cstdint>
#include <vector>

#include "raytrace/embree_scene.h"

namespace penumbra {

struct UserGeometryHit;

/// The shapes copied into flat arrays the callbacks read (the Scene's records
/// also hold names, which would spread the hot data over more cache lines).
/// A user geometry in the sense of embree_user_geometry.h.
struct EmbreeScene::ShapeGeometry {
  std::vector<Shape> shapes;  // object space
  std::vector<Transform> worldFromObject;
  std::vector<Transform> objectFromWorld;
  std::vector<Bounds3> worldBounds;
  std::vector<std::uint8_t> identity;  // 1 where worldFromObject is the identity

  unsigned primitiveCount() const { return unsigned(shapes.size()); }
  Bounds3 primitiveBounds(unsigned prim) const { return worldBounds[prim]; }
  bool intersect(unsigned prim, const Ray& ray, UserGeometryHit& hit) const;
  bool occluded(unsigned prim, const Ray& ray) const;

  std::size_t bytes() const {
    return shapes.capacity() * sizeof(Shape) + 2 * worldFromObject.capacity() * sizeof(Transform) +
           worldBounds.capacity() * sizeof(Bounds3) + identity.capacity();
  }
};

}  // namespace penumbra
