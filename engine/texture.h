#pragma once
// Image textures for diffuse reflectance: linear RGB texels read once per
// file through OpenImageIO (8-bit files are sRGB-decoded, float files taken
// as linear), looked up by surface uv with bilinear filtering.
//
// uv convention (OBJ's, and glTF's after assimp's import): (0, 0) is the
// image's bottom-left corner, (1, 1) its top-right; u runs along a row, v up
// the rows. Texel (x, y) (row y from the top) has its centre at
// ((x + 0.5) / width, 1 - (y + 0.5) / height).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/material.h"
#include "engine/math.h"
#include "engine/status.h"

namespace penumbra {

struct Texture {
  std::string name;  // the file as the scene wrote it, for messages
  int width = 0;
  int height = 0;
  std::vector<Rgb> texels;  // row-major, row 0 at the top, linear reflectance
  Rgb mean{0.0f};           // the average texel: what a surface reflects on the whole

  const Rgb& texel(int x, int y) const { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  /// Bilinear interpolation between the four texel centres around uv.
  Rgb lookup(const Vec2& uv, TextureWrap wrap) const;
  std::size_t memoryBytes() const { return texels.capacity() * sizeof(Rgb); }
};

/// Reads `file` as a reflectance texture. Channels above 1 (float files) are
/// clamped to 1 and counted in `clampedTexels`. The Error names the file and
/// why it could not be read.
Result<Texture> loadTexture(const std::filesystem::path& file, const std::string& nameForMessages,
                            std::size_t* clampedTexels = nullptr);

/// A polygon's texture coordinates at p (in its plane): the (u, v) with
/// p = v0 + u (v1 - v0) + v (v_last - v0), so a rectangle quad spans
/// [0, 1]^2 from its first vertex whatever triangles it was split into.
/// The ray tracer's SurfaceHit::uv for polygons; radiosity elements of a
/// polygon take their corners' uvs from it too.
Vec2 polygonUv(const std::vector<Vec3>& vertices, const Vec3& p);

/// The mean of `texture` over the uv triangle (uv0, uv1, uv2) after `scale`,
/// sampled on a regular barycentric grid of 64 to 4096 points, some 64 per
/// texel covered. For the radiosity mesher: an element's
/// reflectance is the mean over the uv region it covers.
Rgb meanOverTriangle(const Texture& texture, TextureWrap wrap, const Vec2& uv0, const Vec2& uv1, const Vec2& uv2);

}  // namespace penumbra
