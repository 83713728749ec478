#pragma once
// Materials as the scene format names them. Every field defaults to zero, so
// a material pays only for what it names: the flags say which lobes exist and
// the integrators skip the rest.
#include <cstdint>
#include <vector>

#include "engine/math.h"

namespace penumbra {

struct Texture;  // engine/texture.h

/// What a texture lookup does outside [0, 1]^2: repeat the image, or extend its edge texels.
enum class TextureWrap : std::uint8_t { Repeat, Clamp };

struct Material {
  Rgb diffuse{0.0f};       // Lambertian reflectance rho, each channel in [0, 1]
  Rgb emission{0.0f};      // emitted radiance L_e, W sr^-1 m^-2, front faces only for polygons
  Rgb specular{0.0f};      // Phong specular coefficient k_s
  float shininess = 0.0f;  // Phong exponent
  Rgb mirror{0.0f};        // perfect mirror reflectance
  Rgb transmission{0.0f};  // dielectric transmission tint (1 = clear)
  float ior = 1.0f;        // index of refraction of the inside
  Rgb absorption{0.0f};    // Beer-Lambert absorption coefficient sigma_a inside, per scene unit
  // An image texture for the diffuse reflectance: rho(uv) = textureTint *
  // texture(textureScale * uv). With one, `diffuse` holds textureTint times
  // the texture's mean, so code that wants one reflectance per material
  // (radiosity before it samples textures) still sees the right average.
  std::int32_t diffuseTexture = -1;  // index into Scene::textures, or -1
  Rgb textureTint{1.0f};
  Vec2 textureScale{1.0f};
  TextureWrap textureWrap = TextureWrap::Repeat;
  // A procedural checkerboard: squares of side checkerScale alternate between
  // diffuse and checkerColor. 0 = plain diffuse.
  Rgb checkerColor{0.0f};
  float checkerScale = 0.0f;

  PN_HOST_DEVICE bool isEmissive() const { return maxComponent(emission) > 0.0f; }
  PN_HOST_DEVICE bool hasDiffuse() const {
    return maxComponent(diffuse) > 0.0f || diffuseTexture >= 0 || (checkerScale > 0.0f && maxComponent(checkerColor) > 0.0f);
  }
  PN_HOST_DEVICE bool hasSpecular() const { return maxComponent(specular) > 0.0f; }
  PN_HOST_DEVICE bool hasMirror() const { return maxComponent(mirror) > 0.0f; }
  PN_HOST_DEVICE bool hasTransmission() const { return maxComponent(transmission) > 0.0f; }

  /// The diffuse reflectance at world point p of a surface with unit normal
  /// ng. The checkerboard lies in the two axes the normal is least aligned
  /// with, so that a point a rounding error off a plane never changes square.
  PN_HOST_DEVICE Rgb diffuseAt(const Vec3& p, const Vec3& ng) const {
    if (checkerScale <= 0.0f) return diffuse;
    const Vec3 a = glm::abs(ng);
    const int drop = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    long sum = 0;
    for (int i = 0; i < 3; ++i)
      if (i != drop) sum += long(std::floor(p[i] / checkerScale));
    return (sum & 1) ? checkerColor : diffuse;
  }
  /// The same with image textures: `textures` is Scene::textures, uv the
  /// hit's surface parameters (SurfaceHit::uv). Defined in engine/texture.cpp.
  Rgb diffuseAt(const Vec3& p, const Vec3& ng, const Vec2& uv, const std::vector<Texture>& textures) const;
};

/// The diffuse reflectance averaged over the whole surface: the texture's
/// mean times its tint, the checker's two colours' mean, or `diffuse`.
Rgb meanReflectance(const Material& material, const std::vector<Texture>& textures);
/// Averaged over the uv triangle (uv0, uv1, uv2) of a surface (before
/// textureScale): what a radiosity element covering that region reflects.
/// Untextured materials give meanReflectance(material, textures).
Rgb meanReflectance(const Material& material, const std::vector<Texture>& textures, const Vec2& uv0, const Vec2& uv1,
                    const Vec2& uv2);

}  // namespace penumbra
