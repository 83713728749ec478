#include "engine/texture.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/image_io.h"

namespace penumbra {
namespace {

int wrapIndex(int i, int n, TextureWrap wrap) {
  if (wrap == TextureWrap::Clamp) return std::clamp(i, 0, n - 1);
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

Rgb Texture::lookup(const Vec2& uv, TextureWrap wrap) const {
  // Continuous texel coordinates whose integers are texel centres; row 0 is v = 1.
  float x = uv.x * float(width) - 0.5f;
  float y = (1.0f - uv.y) * float(height) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return mean;
  if (wrap == TextureWrap::Repeat) {
    // Brought into one period first, so that huge uvs (planes in scene
    // units) keep their fractional part's precision in the int conversion.
    x -= float(width) * std::floor(x / float(width));
    y -= float(height) * std::floor(y / float(height));
  } else {
    x = std::clamp(x, -1.0f, float(width));
    y = std::clamp(y, -1.0f, float(height));
  }
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int x0 = wrapIndex(int(fx0), width, wrap), x1 = wrapIndex(int(fx0) + 1, width, wrap);
  const int y0 = wrapIndex(int(fy0), height, wrap), y1 = wrapIndex(int(fy0) + 1, height, wrap);
  const Rgb top = (1.0f - fx) * texel(x0, y0) + fx * texel(x1, y0);
  const Rgb bottom = (1.0f - fx) * texel(x0, y1) + fx * texel(x1, y1);
  return (1.0f - fy) * top + fy * bottom;
}

Result<Texture> loadTexture(const std::filesystem::path& file, const std::string& nameForMessages,
                            std::size_t* clampedTexels) {
  Result<Image> image = readImage(file);
  if (!image) return Error{fmt::format("texture {}: {}", nameForMessages, image.error().message)};
  if (image->width <= 0 || image->height <= 0)
    return Error{fmt::format("texture {} ({}) has no texels", nameForMessages, file.string())};
  Texture t;
  t.name = nameForMessages;
  t.width = image->width;
  t.height = image->height;
  t.texels = std::move(image.value().pixels);
  std::size_t clamped = 0;
  DVec3 sum(0.0);
  for (Rgb& c : t.texels) {
    const Rgb original = c;
    // A reflectance outside [0, 1] would create or destroy energy; NaN becomes 0.
    for (int k = 0; k < 3; ++k) c[k] = std::isfinite(c[k]) ? std::clamp(c[k], 0.0f, 1.0f) : 0.0f;
    clamped += (c != original) ? 1 : 0;
    sum += DVec3(c);
  }
  t.mean = Rgb(sum / double(t.texels.size()));
  if (clampedTexels) *clampedTexels = clamped;
  return t;
}

Vec2 polygonUv(const std::vector<Vec3>& vertices, const Vec3& p) {
  const Vec3 eu = vertices[1] - vertices[0], ev = vertices.back() - vertices[0], d = p - vertices[0];
  const float uu = glm::dot(eu, eu), uv = glm::dot(eu, ev), vv = glm::dot(ev, ev);
  const float det = uu * vv - uv * uv;
  if (!(det > 0.0f)) return Vec2(0.0f);
  const float du = glm::dot(d, eu), dv = glm::dot(d, ev);
  return Vec2(vv * du - uv * dv, uu * dv - uv * du) / det;
}

Rgb meanOverTriangle(const Texture& texture, TextureWrap wrap, const Vec2& uv0, const Vec2& uv1, const Vec2& uv2) {
  // The triangle's area in texels sets the grid: some 64 samples per texel
  // covered (bilinear texels vary within themselves), at the centroids of
  // n^2 congruent sub-triangles (equal areas, so a plain average is the
  // area mean).
  const Vec2 e1 = (uv1 - uv0) * Vec2(float(texture.width), float(texture.height));
  const Vec2 e2 = (uv2 - uv0) * Vec2(float(texture.width), float(texture.height));
  const double texelArea = 0.5 * std::abs(double(e1.x) * e2.y - double(e1.y) * e2.x);
  const int n = std::clamp(int(std::ceil(8.0 * std::sqrt(texelArea))), 8, 64);
  DVec3 sum(0.0);
  int count = 0;
  const double inv = 1.0 / double(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n - i; ++j) {
      // The upright sub-triangle (i, j), (i+1, j), (i, j+1) and, where it
      // exists, the inverted one (i+1, j), (i, j+1), (i+1, j+1).
      for (int inverted = 0; inverted < 2; ++inverted) {
        if (inverted && i + j + 1 >= n) continue;
        const double a = (double(i) + (inverted ? 2.0 : 1.0) / 3.0) * inv;
        const double b = (double(j) + (inverted ? 2.0 : 1.0) / 3.0) * inv;
        const Vec2 uv = uv0 + float(a) * (uv1 - uv0) + float(b) * (uv2 - uv0);
        sum += DVec3(texture.lookup(uv, wrap));
        ++count;
      }
    }
  return Rgb(sum / double(count));
}

Rgb Material::diffuseAt(const Vec3& p, const Vec3& ng, const Vec2& uv, const std::vector<Texture>& textures) const {
  if (diffuseTexture < 0) return diffuseAt(p, ng);
  return textureTint * textures[std::size_t(diffuseTexture)].lookup(textureScale * uv, textureWrap);
}

Rgb meanReflectance(const Material& material, const std::vector<Texture>& textures) {
  if (material.diffuseTexture < 0) {
    if (material.checkerScale <= 0.0f) return material.diffuse;
    return 0.5f * (material.diffuse + material.checkerColor);  // equal areas of both colours, on average
  }
  return material.textureTint * textures[std::size_t(material.diffuseTexture)].mean;
}

Rgb meanReflectance(const Material& material, const std::vector<Texture>& textures, const Vec2& uv0, const Vec2& uv1,
                    const Vec2& uv2) {
  if (material.diffuseTexture < 0) return meanReflectance(material, textures);
  const Vec2 s = material.textureScale;
  return material.textureTint *
         meanOverTriangle(textures[std::size_t(material.diffuseTexture)], material.textureWrap, s * uv0, s * uv1,
                          s * uv2);
}

}  // namespace penumbra
