#pragma once
// Affine transforms with their inverses kept beside them. Named by direction:
// a Transform called worldFromObject maps object-space points to world space.
#include "engine/bounds.h"
#include "engine/ray.h"

namespace penumbra {

struct Transform {  // 128 bytes: the matrix and its inverse
  Mat4 m = Mat4(1.0f);
  Mat4 mInv = Mat4(1.0f);

  PN_HOST_DEVICE Transform() = default;
  PN_HOST_DEVICE Transform(const Mat4& matrix, const Mat4& inverse) : m(matrix), mInv(inverse) {}
  /// Inverts the matrix; the caller checks invertibility first (see isDegenerate).
  explicit Transform(const Mat4& matrix) : m(matrix), mInv(glm::inverse(matrix)) {}

  static Transform translate(const Vec3& d);
  static Transform scale(const Vec3& s);
  /// Rotation by `radiansAngle` about `axis` (need not be unit), right-handed.
  static Transform rotate(float radiansAngle, const Vec3& axis);

  PN_HOST_DEVICE Transform inverse() const { return {mInv, m}; }
  PN_HOST_DEVICE Transform operator*(const Transform& t) const { return {m * t.m, t.mInv * mInv}; }

  PN_HOST_DEVICE Vec3 point(const Vec3& p) const { return Vec3(m * Vec4(p, 1.0f)); }
  PN_HOST_DEVICE Vec3 vector(const Vec3& v) const { return Mat3(m) * v; }
  /// Normals go through the inverse transpose so they stay perpendicular to the surface.
  PN_HOST_DEVICE Vec3 normal(const Vec3& n) const { return glm::transpose(Mat3(mInv)) * n; }
  PN_HOST_DEVICE Ray ray(const Ray& r) const { return {point(r.origin), r.tMin, vector(r.direction), r.tMax}; }

  /// The ratio of world to object area for a surface element with object
  /// normal n: |det M| |M^-T n| for unit n. Area-light pdfs use it.
  PN_HOST_DEVICE float areaScale(const Vec3& unitNormal) const {
    return std::fabs(glm::determinant(Mat3(m))) * glm::length(glm::transpose(Mat3(mInv)) * unitNormal);
  }

  bool isIdentity() const { return m == Mat4(1.0f); }
  Bounds3 bounds(const Bounds3& b) const;
  /// True when the matrix is singular or badly conditioned enough to lose the
  /// shape (a zero scale, say); scene loading refuses such transforms.
  static bool isDegenerate(const Mat4& m);
};

}  // namespace penumbra
