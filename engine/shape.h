#pragma once
// The analytic shapes: a closed set, dispatched by tag so that the same code
// runs in Embree callbacks, in csg/ and in CUDA kernels. Every shape is a
// solid: a ray meets it in one span [enter, exit] (convex shapes), which is
// what the closest-hit query and CSG's interval arithmetic both need.
#include <cstdint>

#include "engine/bounds.h"
#include "engine/ray.h"

namespace penumbra {

enum class ShapeKind : std::uint8_t { Sphere, Box, Cylinder, Cone, Plane };

struct Sphere {  // 16 bytes
  Vec3 center;
  float radius;
};

struct Box {  // 24 bytes
  Vec3 lower;
  Vec3 upper;
};

/// A solid cylinder capped at both ends (POV-Ray's cylinder).
struct Cylinder {  // 28 bytes
  Vec3 base;
  float radius;
  Vec3 top;
};

/// A solid truncated cone capped at both ends (POV-Ray's cone); topRadius 0 is a full cone.
struct Cone {  // 32 bytes
  Vec3 base;
  float baseRadius;
  Vec3 top;
  float topRadius;
};

/// The half-space dot(normal, p) <= offset; its boundary is the infinite
/// plane and the normal (unit) points out of the solid.
struct Plane {  // 16 bytes
  Vec3 normal;
  float offset;
};

struct Shape {  // 36 bytes: the largest member and the tag
  union {
    Sphere sphere;
    Box box;
    Cylinder cylinder;
    Cone cone;
    Plane plane;
  };
  ShapeKind kind;

  PN_HOST_DEVICE Shape() : sphere{Vec3(0.0f), 1.0f}, kind(ShapeKind::Sphere) {}
  PN_HOST_DEVICE Shape(const Sphere& s) : sphere(s), kind(ShapeKind::Sphere) {}
  PN_HOST_DEVICE Shape(const Box& b) : box(b), kind(ShapeKind::Box) {}
  PN_HOST_DEVICE Shape(const Cylinder& c) : cylinder(c), kind(ShapeKind::Cylinder) {}
  PN_HOST_DEVICE Shape(const Cone& c) : cone(c), kind(ShapeKind::Cone) {}
  PN_HOST_DEVICE Shape(const Plane& p) : plane(p), kind(ShapeKind::Plane) {}
};

/// Where a ray crosses a solid's boundary: the ray parameter and the outward
/// unit normal there, in the shape's own space.
struct SpanPoint {  // 16 bytes
  float t;
  Vec3 normal;
};

/// The part of a ray inside a solid. Half-spaces and rays starting inside give
/// enter.t = -inf or exit.t = +inf; the span is not clipped to the ray's extent.
struct SolidSpan {  // 32 bytes
  SpanPoint enter;
  SpanPoint exit;
};

/// A point on a shape's surface with its outward normal and a bound on the
/// point's floating-point error, for robust secondary-ray origins.
struct SurfacePoint {
  Vec3 p;
  Vec3 pError;
  Vec3 normal;
  Vec2 uv;
};

struct AreaSample {
  Vec3 p;
  Vec3 normal;
  float pdfArea;  // with respect to surface area, in the shape's own space
};

}  // namespace penumbra
