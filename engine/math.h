#pragma once
// Vector and matrix types of the whole engine (GLM), usable in device code.
#include "engine/hostdevice.h"

#if defined(__CUDACC__)
#include <cuda.h>  // CUDA_VERSION: GLM_FORCE_CUDA makes GLM read it without including it, and nvcc defines none
#define GLM_FORCE_CUDA
#endif
#define GLM_FORCE_XYZW_ONLY
#include <glm/glm.hpp>

#include <cmath>
#include <limits>

namespace penumbra {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;
using DVec3 = glm::dvec3;
/// Linear RGB, one float per channel: radiance, reflectance or power.
using Rgb = glm::vec3;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

PN_HOST_DEVICE inline float radians(float degrees) { return degrees * (kPi / 180.0f); }

PN_HOST_DEVICE inline bool isFinite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

PN_HOST_DEVICE inline float maxComponent(const Vec3& v) { return glm::max(v.x, glm::max(v.y, v.z)); }

PN_HOST_DEVICE inline float luminance(const Rgb& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

/// An orthonormal basis around a unit vector n (Duff et al. 2017, branchless).
PN_HOST_DEVICE inline void orthonormalBasis(const Vec3& n, Vec3& tangent, Vec3& bitangent) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  tangent = Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  bitangent = Vec3(b, sign + n.y * n.y * a, -n.y);
}

/// The error bound of a product of n roundings in Real (pbrt's gamma_n): n u / (1 - n u).
template <typename Real = float>
PN_HOST_DEVICE inline constexpr Real gammaBound(int n) {
  constexpr Real halfUlp = std::numeric_limits<Real>::epsilon() * Real(0.5);
  return (Real(n) * halfUlp) / (Real(1) - Real(n) * halfUlp);
}

}  // namespace penumbra
