#pragma once
// Arbitrary output variables: the layers beside the beauty image that
// compositing and denoisers take. They come from the same camera samples as
// the image (the same seed, pixel and sample index give the same ray), traced
// to their first hit by one pass of their own, so that no integrator carries
// them and a render that asks for none pays nothing.
//   alpha     filtered coverage: the fraction of a pixel's samples that hit geometry, in [0, 1]
//   albedo    filtered mean of the first hit's reflectance: diffuse (textured) + mirror + transmission, at most 1
//   normal    filtered mean of the first hit's unit shading normal, world space, on its front side
//   depth     the nearest camera-space depth (distance from the eye along the view axis) among the
//             pixel's samples, scene units; +inf where every sample missed
//   variance  the estimated variance of the pixel's value (the film's weighted mean), per channel
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/image.h"
#include "engine/status.h"
#include "raytrace/film.h"

namespace penumbra {

struct RenderContext;

enum class Aov : std::uint8_t { Alpha = 1, Albedo = 2, Normal = 4, Depth = 8, Variance = 16 };

/// A set of AOVs, parsed from "albedo,normal,depth,variance,alpha".
class AovSet {
 public:
  AovSet() = default;
  static Result<AovSet> parse(std::string_view list);
  /// "alpha, albedo, normal, depth, variance", for messages and --help.
  static std::string names();

  bool has(Aov a) const { return (bits_ & std::uint8_t(a)) != 0; }
  void add(Aov a) { bits_ |= std::uint8_t(a); }
  bool empty() const { return bits_ == 0; }
  /// Whether any layer needs the first-hit pass (all but variance do).
  bool needsFirstHits() const { return (bits_ & ~std::uint8_t(Aov::Variance)) != 0; }
  /// The set as one byte and back, for checkpoints; bits no AOV has are dropped.
  std::uint8_t bits() const { return bits_; }
  static AovSet fromBits(std::uint8_t bits);
  bool operator==(const AovSet&) const = default;

 private:
  std::uint8_t bits_ = 0;
};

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

/// The empty layers of `aovs` for an image of the window's size, in a fixed
/// order (alpha, albedo, normal, depth, variance).
std::vector<ImageLayer> makeAovLayers(AovSet aovs, int width, int height);

}  // namespace penumbra
