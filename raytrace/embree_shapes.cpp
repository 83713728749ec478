// The analytic shapes as one Embree user geometry: primitive i is
// Scene::shapes[i]. Rays reach the callbacks in world space (the geometry
// sits in the top-level scene) and are moved into each shape's own space,
// where engine/shape_intersect.h finds the boundary crossing; an affine map
// leaves the ray parameter t unchanged, so t goes back to Embree as it is.
#include "engine/shape_intersect.h"
#include "raytrace/embree_scene.h"
#include "raytrace/embree_shapes.h"
#include "raytrace/embree_user_geometry.h"
#include "raytrace/float_error.h"

namespace penumbra {

using ShapeGeometry = EmbreeScene::ShapeGeometry;

namespace {

/// The ray moved into the shape's space; false when the shape is not crossed in (tMin, tMax).
bool crossShape(const ShapeGeometry& g, unsigned prim, const Ray& world, SpanPoint& crossing) {
  const Ray object = g.identity[prim] ? world : g.objectFromWorld[prim].ray(world);
  if (!closestHit(g.shapes[prim], object, crossing)) return false;
  return crossing.t > world.tMin && crossing.t < world.tMax;
}

}  // namespace

bool ShapeGeometry::intersect(unsigned prim, const Ray& ray, UserGeometryHit& hit) const {
  SpanPoint crossing;
  if (!crossShape(*this, prim, ray, crossing)) return false;
  hit.t = crossing.t;
  hit.ng = identity[prim] ? crossing.normal : worldFromObject[prim].normal(crossing.normal);
  return true;
}

bool ShapeGeometry::occluded(unsigned prim, const Ray& ray) const {
  SpanPoint crossing;
  return crossShape(*this, prim, ray, crossing);
}

std::size_t EmbreeScene::shapeBytes() const { return shapes_ ? shapes_->bytes() : 0; }

Status EmbreeScene::addShapes() {
  const Scene& scene = *scene_;
  if (scene.shapes.empty()) return {};

  const Bounds3 planeBox = unboundedStandIn(scene);  // planes are unbounded

  shapes_ = std::make_unique<ShapeGeometry>();
  ShapeGeometry& g = *shapes_;
  const std::size_t count = scene.shapes.size();
  g.shapes.reserve(count);
  g.worldFromObject.reserve(count);
  g.objectFromWorld.reserve(count);
  g.worldBounds.reserve(count);
  g.identity.reserve(count);
  for (const ShapeInstance& s : scene.shapes) {
    if (s.material >= scene.materials.size())
      return Error{"shape \"" + s.name + "\" names material " + std::to_string(s.material) + " of " +
                   std::to_string(scene.materials.size())};
    g.shapes.push_back(s.shape);
    g.worldFromObject.push_back(s.worldFromObject);
    g.objectFromWorld.push_back(s.worldFromObject.inverse());
    g.identity.push_back(s.worldFromObject.isIdentity() ? 1 : 0);
    const Bounds3 local = shapeBounds(s.shape);
    const bool bounded = isFinite(local.lower) && isFinite(local.upper);
    g.worldBounds.push_back(bounded ? s.worldFromObject.bounds(local) : planeBox);
  }

  shapeGeometry_ = std::uint32_t(topGeometries_.size());
  attachUserGeometry(device_, top_, shapeGeometry_, g);
  topGeometries_.push_back({SurfaceKind::Shape, 0});
  return checkDevice("adding the analytic shapes");
}

SurfaceHit EmbreeScene::shapeSurface(const Ray& ray, const RayHit& hit) const {
  const ShapeGeometry& g = *shapes_;
  const std::uint32_t prim = hit.primId;
  const Transform& worldFromObject = g.worldFromObject[prim];
  const bool identity = g.identity[prim] != 0;
  const Ray object = identity ? ray : g.objectFromWorld[prim].ray(ray);
  // The world normal Embree returned, taken back to object space by the
  // transpose of M (the inverse of the normal map M^-T): no second intersection needed.
  const Vec3 objectNormal = identity ? hit.ng : glm::transpose(Mat3(worldFromObject.m)) * hit.ng;
  const SurfacePoint sp = surfacePoint(g.shapes[prim], object, SpanPoint{hit.t, glm::normalize(objectNormal)});

  SurfaceHit s;
  if (identity) {
    s.p = sp.p;
    s.pError = sp.pError;
    s.ng = glm::normalize(sp.normal);
  } else {
    s.p = transformPointWithError(worldFromObject, sp.p, sp.pError, s.pError);
    s.ng = glm::normalize(worldFromObject.normal(sp.normal));
  }
  s.ns = s.ng;
  s.uv = sp.uv;
  s.t = hit.t;
  s.material = scene_->shapes[prim].material;
  s.frontFace = glm::dot(ray.direction, s.ng) < 0.0f;
  s.kind = SurfaceKind::Shape;
  s.object = prim;
  s.primitive = 0;
  return s;
}

}  // namespace penumbra
