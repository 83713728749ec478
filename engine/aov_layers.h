#pragma once
// The AOV layers an image may carry beside its colour, and how a pixel's sums
// become their values: written once for both renderers (raytrace/aov.h sums
// them tile by tile on the CPU, cuda/'s wavefront stages per pixel).
//   alpha     filtered coverage: the fraction of a pixel's samples that hit geometry, in [0, 1]
//   albedo    filtered mean of the first hit's reflectance: diffuse (textured) + mirror + transmission, at most 1
//   normal    filtered mean of the first hit's unit shading normal, world space, on its front side
//   depth     the nearest camera-space depth (distance from the eye along the view axis) among the
//             pixel's samples, scene units; +inf where every sample missed
//   variance  the estimated variance of the pixel's value (the film's weighted mean), per channel
// The first-hit layers (all but variance) are summed over the samples of the
// image's sample passes, not over adaptive sampling's extra samples.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/image.h"
#include "engine/material.h"
#include "engine/math.h"
#include "engine/status.h"

namespace penumbra {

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

/// The albedo layer's value at a hit: what a denoiser takes as the surface's
/// colour, the fraction of light it reflects or transmits by any lobe but the
/// glossy highlight, given the diffuse reflectance there (textures resolved).
PN_HOST_DEVICE inline Rgb aovAlbedo(const Material& m, const Rgb& diffuseHere) {
  return glm::min(diffuseHere + m.mirror + m.transmission, Rgb(1.0f));
}

/// The empty layers of `aovs` for an image of the window's size, in a fixed
/// order (alpha, albedo, normal, depth, variance).
std::vector<ImageLayer> makeAovLayers(AovSet aovs, int width, int height);

/// One pixel's first-hit sums, in double and in sample order as the
/// renderers keep them, and its variance (weightedMeanVariance of the film's
/// sums); a layer reads only what it needs.
struct AovPixel {
  double firstHitWeight = 0.0;  // sum w over the first-hit samples, hit or not
  double coverage = 0.0;        // sum w over those that hit
  DVec3 albedo{0.0};            // sum w albedo
  DVec3 normal{0.0};            // sum w n
  float depth = kInfinity;      // min over the hits
  Rgb variance{0.0f};
};

/// Writes pixel `index` (row-major in the layers' image) of every layer made
/// by makeAovLayers.
void writeAovPixel(std::vector<ImageLayer>& layers, std::size_t index, const AovPixel& pixel);

/// The estimated variance of a weighted mean from its sums: sum w^2 (L - m)^2
/// / (sum w)^2, expanded so that the mean need not be known while samples
/// arrive; zero where the weights sum to zero.
Rgb weightedMeanVariance(const DVec3& weightedSum, double weightSum, const DVec3& squaredWeightedSquares,
                         const DVec3& squaredWeightedSum, double squaredWeightSum);

}  // namespace penumbra
