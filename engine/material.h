#pragma once
// Materials as the scene format names them. Every field defaults to zero, so
// a material pays only for what it names: the flags say which lobes exist and
// the integrators skip the rest.
#include <cstdint>

#include "engine/math.h"

namespace penumbra {

struct Material {
  Rgb diffuse{0.0f};       // Lambertian reflectance rho, each channel in [0, 1]
  Rgb emission{0.0f};      // emitted radiance L_e, W sr^-1 m^-2, front faces only for polygons
  Rgb specular{0.0f};      // Phong specular coefficient k_s
  float shininess = 0.0f;  // Phong exponent
  Rgb mirror{0.0f};        // perfect mirror reflectance
  Rgb transmission{0.0f};  // dielectric transmission tint (1 = clear)
  float ior = 1.0f;        // index of refraction of the inside
  Rgb absorption{0.0f};    // Beer-Lambert absorption coefficient sigma_a inside, per scene unit
  std::int32_t diffuseTexture = -1;  // index into Scene::textures, or -1
  // A procedural checkerboard: squares of side checkerScale alternate between
  // diffuse and checkerColor. 0 = plain diffuse.
  Rgb checkerColor{0.0f};
  float checkerScale = 0.0f;

  bool isEmissive() const { return maxComponent(emission) > 0.0f; }
  bool hasDiffuse() const {
    return maxComponent(diffuse) > 0.0f || diffuseTexture >= 0 || (checkerScale > 0.0f && maxComponent(checkerColor) > 0.0f);
  }
  bool hasSpecular() const { return maxComponent(specular) > 0.0f; }
  bool hasMirror() const { return maxComponent(mirror) > 0.0f; }
  bool hasTransmission() const { return maxComponent(transmission) > 0.0f; }

  /// The diffuse reflectance at world point p of a surface with unit normal
  /// ng. The checkerboard lies in the two axes the normal is least aligned
  /// with, so that a point a rounding error off a plane never changes square.
  Rgb diffuseAt(const Vec3& p, const Vec3& ng) const {
    if (checkerScale <= 0.0f) return diffuse;
    const Vec3 a = glm::abs(ng);
    const int drop = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    long sum = 0;
    for (int i = 0; i < 3; ++i)
      if (i != drop) sum += long(std::floor(p[i] / checkerScale));
    return (sum & 1) ? checkerColor : diffuse;
  }
};

}  // namespace penumbra
