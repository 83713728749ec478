#pragma once
// The AOV layers (engine/aov_layers.h: which there are, what each holds) on
// the CPU. They come from the same camera samples as the image (the same
// seed, pixel and sample index give the same ray), traced to their first hit
// by one pass of their own, so that no integrator carries them and a render
// that asks for none pays nothing.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/aov_layers.h"
#include "engine/image.h"
#include "engine/status.h"
#include "raytrace/film.h"

namespace penumbra {

struct RenderContext;

/// One tile's AOV sums, kept like FilmTile's: in sample order, in double.
class AovTile {
 public:
  void reset(const TileRect& rect, AovSet aovs);
  /// Traces samples [sampleBegin, sampleEnd) of every pixel of the tile to
  /// their first hits; returns the rays traced.
  std::uint64_t addSamples(const RenderContext& context, std::uint32_t sampleBegin, std::uint32_t sampleEnd);
  const TileRect& rect() const { return rect_; }
  /// The sums as raw bytes, like FilmTile::sumBytes(); their sizes follow from reset().
  std::vector<std::span<std::byte>> sumBytes();
  std::vector<std::span<const std::byte>> sumBytes() const;

  /// Writes the tile's resolved values into the layers made by makeAovLayers.
  void writeTo(std::vector<ImageLayer>& layers, const TileRect& window, const FilmTile& film) const;

 private:
  std::size_t index(int x, int y) const { return rect_.index(x, y); }

  TileRect rect_;
  AovSet aovs_;
  std::vector<double> weightSum_;
  std::vector<double> coverage_;
  std::vector<DVec3> albedo_;
  std::vector<DVec3> normal_;
  std::vector<float> depth_;
};

}  // namespace penumbra
