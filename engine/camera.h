#pragma once
// Pinhole and thin-lens cameras. The camera looks down its own -z; image
// y runs downwards (row 0 is the top of the picture).
#include "engine/ray.h"

namespace penumbra {

struct Camera {
  Vec3 eye{0.0f, 0.0f, 0.0f};      // position of the pinhole or lens centre, world units
  Vec3 lookAt{0.0f, 0.0f, -1.0f};  // a point the optical axis passes through
  Vec3 up{0.0f, 1.0f, 0.0f};       // world direction that appears upwards; need not be unit
  float fovY = radians(45.0f);     // full vertical field of view, radians
  int width = 512;                 // pixels
  int height = 512;                // pixels
  float lensRadius = 0.0f;         // thin-lens aperture radius, world units; 0 is a pinhole
  float focusDistance = 1.0f;      // distance along the axis that is in focus, world units

  float aspect() const { return float(width) / float(height); }
};

/// The orthonormal frame and film scale derived from a Camera once, so that
/// making a ray costs a few multiply-adds.
struct CameraFrame {
  Vec3 eye;
  Vec3 right, upward, back;  // camera x, y, z in world space (the view looks along -back)
  float tanHalfFovY;
  float aspect;
  float invWidth, invHeight;
  float lensRadius, focusDistance;

  explicit CameraFrame(const Camera& c)
      : eye(c.eye),
        tanHalfFovY(std::tan(0.5f * c.fovY)),
        aspect(c.aspect()),
        invWidth(1.0f / float(c.width)),
        invHeight(1.0f / float(c.height)),
        lensRadius(c.lensRadius),
        focusDistance(c.focusDistance) {
    back = glm::normalize(c.eye - c.lookAt);
    right = glm::normalize(glm::cross(c.up, back));
    upward = glm::cross(back, right);
  }

  /// The ray through film position (x, y) in pixels from the top-left corner,
  /// with lens sample u in [0,1)^2 (ignored for a pinhole). Direction is unit.
  PN_HOST_DEVICE Ray generate(float x, float y, Vec2 u = Vec2(0.5f)) const {
    const float sx = (2.0f * x * invWidth - 1.0f) * tanHalfFovY * aspect;
    const float sy = (1.0f - 2.0f * y * invHeight) * tanHalfFovY;
    Vec3 dir = glm::normalize(sx * right + sy * upward - back);
    Vec3 origin = eye;
    if (lensRadius > 0.0f) {
      // Concentric disk mapping keeps the stratification of u on the lens.
      const Vec2 d = concentricDisk(u) * lensRadius;
      const float tFocus = focusDistance / glm::dot(dir, -back);
      const Vec3 focus = eye + tFocus * dir;
      origin = eye + d.x * right + d.y * upward;
      dir = glm::normalize(focus - origin);
    }
    return {origin, 0.0f, dir, kInfinity};
  }

  PN_HOST_DEVICE static Vec2 concentricDisk(Vec2 u) {
    const Vec2 o = 2.0f * u - Vec2(1.0f);
    if (o.x == 0.0f && o.y == 0.0f) return Vec2(0.0f);
    float r, theta;
    if (std::fabs(o.x) > std::fabs(o.y)) {
      r = o.x;
      theta = (kPi / 4.0f) * (o.y / o.x);
    } else {
      r = o.y;
      theta = (kPi / 2.0f) - (kPi / 4.0f) * (o.x / o.y);
    }
    return r * Vec2(std::cos(theta), std::sin(theta));
  }
};

}  // namespace penumbra
