// The analytic shapes in the Embree scene. In scenes with many spheres
// (EmbreeBuildOptions::nativeSphereMinimum), those whose transform is a
// similarity become one geometry of Embree's own sphere primitives
// (raytrace/native_spheres.h); the rest are one user geometry whose
// primitive i is Scene::shapes[userShape[i]]. Rays reach the user callbacks
// in world space (the geometry sits in the top-level scene) and are moved
// into each shape's own space, where engine/shape_intersect.h finds the
// boundary crossing; an affine map leaves the ray parameter t unchanged, so
// t goes back to Embree as it is.
#include <embree3/rtcore.h>

#include "engine/float_error.h"
#include "engine/shape_intersect.h"
#include "raytrace/embree_scene.h"
#include "raytrace/embree_shapes.h"
#include "raytrace/embree_user_geometry.h"
#include "raytrace/native_spheres.h"
#include "raytrace/sphere_crossing.h"

namespace penumbra {

using ShapeGeometry = EmbreeScene::ShapeGeometry;

namespace {

/// The first crossing of the shape in (tMin, tMax), found in the shape's
/// space (`object`, where t is the world ray's t); false when there is none.
/// A sphere's crossing comes without its normal (crossing.normal is zero):
/// occlusion needs only t, and a hit's normal is cheaper from its point.
bool crossShape(const ShapeGeometry& g, unsigned prim, const Ray& world, Ray& object, SpanPoint& crossing) {
  object = g.identity[prim] ? world : g.objectFromWorld[prim].ray(world);
  const Shape& shape = g.shapes[prim];
  if (shape.kind == ShapeKind::Sphere) {
    crossing.normal = Vec3(0.0f);
    return firstSphereCrossing(shape.sphere, object, crossing.t);
  }
  if (!closestHit(shape, object, crossing)) return false;
  return crossing.t > world.tMin && crossing.t < world.tMax;
}

/// Only image textures read a hit's uv (checkers use the point), so the
/// spheres' atan2 and acos are spent on those alone.
bool readsUv(const Material& m) { return m.diffuseTexture >= 0; }

}  // namespace

bool ShapeGeometry::intersect(unsigned prim, const Ray& ray, UserGeometryHit& hit) const {
  Ray object;
  SpanPoint crossing;
  if (!crossShape(*this, prim, ray, object, crossing)) return false;
  // shapeSurface reprojects the point and reads this normal only at a
  // sphere's centre, so a sphere's need not be unit.
  const Shape& shape = shapes[prim];
  const Vec3 normal = shape.kind == ShapeKind::Sphere ? object.at(crossing.t) - shape.sphere.center : crossing.normal;
  hit.t = crossing.t;
  hit.ng = identity[prim] ? normal : worldFromObject[prim].normal(normal);
  return true;
}

bool ShapeGeometry::occluded(unsigned prim, const Ray& ray) const {
  Ray object;
  SpanPoint crossing;
  return crossShape(*this, prim, ray, object, crossing);
}

std::size_t EmbreeScene::shapeBytes() const { return shapes_ ? shapes_->bytes() : 0; }

std::size_t EmbreeScene::nativeSphereCount() const { return shapes_ ? shapes_->nativeSpheres.size() : 0; }

Status EmbreeScene::addShapes() {
  const Scene& scene = *scene_;
  if (scene.shapes.empty()) return {};

  const Bounds3 planeBox = unboundedStandIn(scene);  // planes are unbounded

  // Which spheres Embree could trace itself: a radius 0 marks the rest.
  std::vector<Sphere> world(scene.shapes.size(), Sphere{Vec3(0.0f), 0.0f});
  std::size_t nativeCandidates = 0;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const ShapeInstance& s = scene.shapes[i];
    if (s.shape.kind != ShapeKind::Sphere) continue;
    const Sphere w = worldSphere(s.shape.sphere, s.worldFromObject);
    if (!(w.radius > 0.0f) || !std::isfinite(w.radius) || !isFinite(w.center)) continue;
    world[i] = w;
    ++nativeCandidates;
  }
  const bool native = nativeCandidates > 0 && nativeCandidates >= options_.nativeSphereMinimum;

  shapes_ = std::make_unique<ShapeGeometry>();
  ShapeGeometry& g = *shapes_;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const ShapeInstance& s = scene.shapes[i];
    if (native && world[i].radius > 0.0f) {
      g.nativeSpheres.push_back(world[i]);
      g.nativeShape.push_back(std::uint32_t(i));
      continue;
    }
    g.userShape.push_back(std::uint32_t(i));
    g.shapes.push_back(s.shape);
    g.worldFromObject.push_back(s.worldFromObject);
    g.objectFromWorld.push_back(s.worldFromObject.inverse());
    g.identity.push_back(s.worldFromObject.isIdentity() ? 1 : 0);
    const Bounds3 local = shapeBounds(s.shape);
    const bool bounded = isFinite(local.lower) && isFinite(local.upper);
    g.worldBounds.push_back(bounded ? s.worldFromObject.bounds(local) : planeBox);
  }

  if (!g.nativeSpheres.empty()) {
    RTCGeometry handle = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* points = static_cast<float*>(rtcSetNewGeometryBuffer(handle, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                               4 * sizeof(float), g.nativeSpheres.size()));
    if (!points) {
      rtcReleaseGeometry(handle);
      return checkDevice("allocating the spheres");
    }
    for (const Sphere& sphere : g.nativeSpheres) {
      *points++ = sphere.center.x;
      *points++ = sphere.center.y;
      *points++ = sphere.center.z;
      *points++ = sphere.radius;
    }
    rtcCommitGeometry(handle);
    g.nativeGeometry = std::uint32_t(topGeometries_.size());
    rtcAttachGeometryByID(top_, handle, g.nativeGeometry);
    rtcReleaseGeometry(handle);
    topGeometries_.push_back({SurfaceKind::Shape, 0});
  }
  if (!g.shapes.empty()) {
    shapeGeometry_ = std::uint32_t(topGeometries_.size());
    attachUserGeometry(device_, top_, shapeGeometry_, g);
    topGeometries_.push_back({SurfaceKind::Shape, 0});
  }
  return checkDevice("adding the analytic shapes");
}

SurfaceHit EmbreeScene::shapeSurface(const Ray& ray, const RayHit& hit) const {
  const ShapeGeometry& g = *shapes_;
  const std::uint32_t prim = hit.primId;
  const bool native = hit.geomId == g.nativeGeometry;
  const std::uint32_t shapeIndex = native ? g.nativeShape[prim] : g.userShape[prim];
  const ShapeInstance& instance = scene_->shapes[shapeIndex];

  SurfaceHit s;
  if (native) {
    // Embree's Ng is the world vector from the centre to the hit; it only
    // stands in for a hit exactly at the centre.
    const Sphere& sphere = g.nativeSpheres[prim];
    const SurfacePoint sp = sphereHitPoint(sphere, ray, hit.t, glm::normalize(hit.ng));
    s.p = sp.p;
    s.pError = sp.pError;
    s.ng = glm::normalize(sp.normal);
    s.uv = Vec2(0.0f);
    if (readsUv(scene_->materials[instance.material])) {
      const bool identity = instance.worldFromObject.isIdentity();
      s.uv = sphereUv(identity ? sp.normal : glm::normalize(Mat3(instance.worldFromObject.mInv) * sp.normal));
    }
  } else {
    const Transform& worldFromObject = g.worldFromObject[prim];
    const bool identity = g.identity[prim] != 0;
    const Ray object = identity ? ray : g.objectFromWorld[prim].ray(ray);
    // The world normal Embree returned, taken back to object space by the
    // transpose of M (the inverse of the normal map M^-T): no second intersection needed.
    const Vec3 objectNormal = identity ? hit.ng : glm::transpose(Mat3(worldFromObject.m)) * hit.ng;
    const Shape& shape = g.shapes[prim];
    const SpanPoint crossing{hit.t, glm::normalize(objectNormal)};
    SurfacePoint sp;
    if (shape.kind == ShapeKind::Sphere) {
      sp = sphereHitPoint(shape.sphere, object, crossing.t, crossing.normal);
      if (readsUv(scene_->materials[instance.material])) sp.uv = sphereUv(sp.normal);
    } else {
      sp = surfacePoint(shape, object, crossing);
    }
    if (identity) {
      s.p = sp.p;
      s.pError = sp.pError;
      s.ng = glm::normalize(sp.normal);
    } else {
      s.p = transformPointWithError(worldFromObject, sp.p, sp.pError, s.pError);
      s.ng = glm::normalize(worldFromObject.normal(sp.normal));
    }
    s.uv = sp.uv;
  }
  s.ns = s.ng;
  s.t = hit.t;
  s.material = instance.material;
  s.frontFace = glm::dot(ray.direction, s.ng) < 0.0f;
  s.kind = SurfaceKind::Shape;
  s.object = shapeIndex;
  s.primitive = 0;
  return s;
}

}  // namespace penumbra
