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

  bool isEmissive() const { return maxComponent(emission) > 0.0f; }
  bool hasDiffuse() const { return maxComponent(diffuse) > 0.0f || diffuseTexture >= 0; }
  bool hasSpecular() const { return maxComponent(specular) > 0.0f; }
  bool hasMirror() const { return maxComponent(mirror) > 0.0f; }
  bool hasTransmission() const { return maxComponent(transmission) > 0.0f; }
};

}  // namespace penumbra
