// The analytic shapes as one Embree user geometry: primitive i is
// Scene::shapes[i]. Rays reach the callbacks in world space (the geometry
// sits in the top-level scene) and are moved into each shape's own space,
// where engine/shape_intersect.h finds the boundary crossing; an affine map
// leaves the ray parameter t unchanged, so t goes back to Embree as it is.
#include <embree3/rtcore.h>

#include "engine/shape_intersect.h"
#include "raytrace/embree_scene.h"
#include "raytrace/embree_shapes.h"
#include "raytrace/float_error.h"

namespace penumbra {

namespace {

using ShapeGeometry = EmbreeScene::ShapeGeometry;

void shapeBoundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* g = static_cast<const ShapeGeometry*>(args->geometryUserPtr);
  const Bounds3& b = g->worldBounds[args->primID];
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lower.x;
  out->lower_y = b.lower.y;
  out->lower_z = b.lower.z;
  out->upper_x = b.upper.x;
  out->upper_y = b.upper.y;
  out->upper_z = b.upper.z;
}

/// The lane's ray moved into the shape's space; false when the shape is not crossed in (tnear, tfar).
bool crossLane(const ShapeGeometry& g, unsigned prim, RTCRayN* rays, unsigned n, unsigned lane, SpanPoint& crossing) {
  const Ray world{Vec3(RTCRayN_org_x(rays, n, lane), RTCRayN_org_y(rays, n, lane), RTCRayN_org_z(rays, n, lane)),
                  RTCRayN_tnear(rays, n, lane),
                  Vec3(RTCRayN_dir_x(rays, n, lane), RTCRayN_dir_y(rays, n, lane), RTCRayN_dir_z(rays, n, lane)),
                  RTCRayN_tfar(rays, n, lane)};
  const Ray object = g.identity[prim] ? world : g.objectFromWorld[prim].ray(world);
  if (!closestHit(g.shapes[prim], object, crossing)) return false;
  return crossing.t > world.tMin && crossing.t < world.tMax;
}

void shapeIntersectCallback(const RTCIntersectFunctionNArguments* args) {
  const auto* g = static_cast<const ShapeGeometry*>(args->geometryUserPtr);
  const unsigned n = args->N;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned lane = 0; lane < n; ++lane) {
    if (args->valid[lane] != -1) continue;
    SpanPoint crossing;
    if (!crossLane(*g, args->primID, rays, n, lane, crossing)) continue;
    const Vec3 ng = g->identity[args->primID] ? crossing.normal : g->worldFromObject[args->primID].normal(crossing.normal);
    RTCRayN_tfar(rays, n, lane) = crossing.t;
    RTCHitN_Ng_x(hits, n, lane) = ng.x;
    RTCHitN_Ng_y(hits, n, lane) = ng.y;
    RTCHitN_Ng_z(hits, n, lane) = ng.z;
    RTCHitN_u(hits, n, lane) = 0.0f;
    RTCHitN_v(hits, n, lane) = 0.0f;
    RTCHitN_primID(hits, n, lane) = args->primID;
    RTCHitN_geomID(hits, n, lane) = args->geomID;
    RTCHitN_instID(hits, n, lane, 0) = args->context->instID[0];
  }
}

void shapeOccludedCallback(const RTCOccludedFunctionNArguments* args) {
  const auto* g = static_cast<const ShapeGeometry*>(args->geometryUserPtr);
  const unsigned n = args->N;
  for (unsigned lane = 0; lane < n; ++lane) {
    if (args->valid[lane] != -1) continue;
    SpanPoint crossing;
    if (crossLane(*g, args->primID, args->ray, n, lane, crossing)) RTCRayN_tfar(args->ray, n, lane) = -kInfinity;
  }
}

}  // namespace

std::size_t EmbreeScene::shapeBytes() const { return shapes_ ? shapes_->bytes() : 0; }

Status EmbreeScene::addShapes() {
  const Scene& scene = *scene_;
  if (scene.shapes.empty()) return {};

  // A plane is unbounded, but Embree's builder needs finite boxes. We give it
  // a cube 1e5 times the size of everything else (camera included) around
  // the scene's centre: a ray from anywhere near the scene that meets the
  // plane beyond that distance does so at a grazing angle under which the
  // plane's visible strip is far thinner than a pixel, so nothing is lost.
  Bounds3 rest = scene.bounds();
  if (isFinite(scene.camera.eye)) rest.extend(scene.camera.eye);
  if (rest.empty()) rest = Bounds3(Vec3(-1.0f), Vec3(1.0f));
  const float extent = std::max(maxComponent(rest.diagonal()), 1.0f);
  const Bounds3 planeBox(rest.center() - Vec3(1e5f * extent), rest.center() + Vec3(1e5f * extent));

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

  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, unsigned(count));
  rtcSetGeometryUserData(geometry, shapes_.get());
  rtcSetGeometryBoundsFunction(geometry, &shapeBoundsCallback, shapes_.get());
  rtcSetGeometryIntersectFunction(geometry, &shapeIntersectCallback);
  rtcSetGeometryOccludedFunction(geometry, &shapeOccludedCallback);
  rtcCommitGeometry(geometry);
  shapeGeometry_ = std::uint32_t(topGeometries_.size());
  rtcAttachGeometryByID(top_, geometry, shapeGeometry_);
  rtcReleaseGeometry(geometry);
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
