#include "engine/transform.h"

#include <glm/gtc/matrix_transform.hpp>

namespace penumbra {

Transform Transform::translate(const Vec3& d) {
  return {glm::translate(Mat4(1.0f), d), glm::translate(Mat4(1.0f), -d)};
}

Transform Transform::scale(const Vec3& s) {
  return {glm::scale(Mat4(1.0f), s), glm::scale(Mat4(1.0f), 1.0f / s)};
}

Transform Transform::rotate(float radiansAngle, const Vec3& axis) {
  const Mat4 r = glm::rotate(Mat4(1.0f), radiansAngle, glm::normalize(axis));
  return {r, glm::transpose(r)};
}

Bounds3 Transform::bounds(const Bounds3& b) const {
  Bounds3 out;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p((corner & 1) ? b.upper.x : b.lower.x, (corner & 2) ? b.upper.y : b.lower.y,
                 (corner & 4) ? b.upper.z : b.lower.z);
    out.extend(point(p));
  }
  return out;
}

bool Transform::isDegenerate(const Mat4& matrix) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(matrix[c][r])) return true;
  const Mat3 l(matrix);
  const float scale = glm::length(l[0]) * glm::length(l[1]) * glm::length(l[2]);
  // |det| over the product of column lengths is 1 for orthogonal columns and 0
  // for collapsed ones; below 1e-6 the inverse loses most of float's digits.
  return scale == 0.0f || std::fabs(glm::determinant(l)) / scale < 1e-6f;
}

}  // namespace penumbra
