#pragma once
// The film: weighted sums of radiance per pixel, kept per tile while the tile
// renders and resolved into the image when it is done. Every sample belongs to
// exactly one pixel (raytrace/filter.h), so tiles touch disjoint pixels and
// need no locks; each pixel's samples are added in the same order whatever
// thread renders them, so the image is bit-identical for any thread count.
//
// A pixel is sum(w L) / sum(w), the sums in double: for an image of constant
// radiance L the quotient rounds back to L exactly, for every filter, negative
// Mitchell weights included.
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "engine/image.h"

namespace penumbra {

/// A rectangle of pixels [x0, x1) x [y0, y1), in image coordinates.
struct TileRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  /// Row-major index of pixel (x, y), which must lie inside, among the rectangle's pixels.
  std::size_t index(int x, int y) const { return std::size_t(y - y0) * std::size_t(width()) + std::size_t(x - x0); }
};

/// The accumulators of one tile's pixels.
class FilmTile {
 public:
  FilmTile() = default;
  explicit FilmTile(const TileRect& rect) { reset(rect); }
  /// Starts over on another rectangle, keeping the allocation.
  void reset(const TileRect& rect);

  const TileRect& rect() const { return rect_; }
  /// Adds a sample of pixel (x, y), which must lie in the tile. Samples with
  /// NaN or infinite radiance or weight are counted and dropped, so that one
  /// bad path can not blacken or whiten a pixel.
  void addSample(int x, int y, const Rgb& radiance, float weight) {
    if (!isFinite(radiance) || !std::isfinite(weight)) {
      ++rejectedSamples_;
      return;
    }
    const std::size_t i = index(x, y);
    weightedSum_[i] += DVec3(radiance) * double(weight);
    weightSum_[i] += double(weight);
    if (!squaredWeightSum_.empty()) addMoments(i, DVec3(radiance), double(weight));
  }
  /// The pixel's value: the weighted mean of its samples; black when the weights sum to zero.
  Rgb pixel(int x, int y) const;
  std::uint64_t rejectedSamples() const { return rejectedSamples_; }

  /// Also keeps the second moments that variance() needs (the variance AOV);
  /// off by default, since they double the tile's memory. Call after reset().
  void keepMoments();
  /// The estimated variance of the pixel's value (the weighted mean), per
  /// channel: sum w^2 (L - mean)^2 / (sum w)^2. Zero without keepMoments().
  Rgb variance(int x, int y) const;

  /// The sums as raw bytes, in a fixed order, so that a checkpoint
  /// (raytrace/checkpoint.h) restores them exactly; their sizes follow from
  /// reset() and keepMoments(), which a restore calls first.
  std::vector<std::span<std::byte>> sumBytes();
  std::vector<std::span<const std::byte>> sumBytes() const;
  void setRejectedSamples(std::uint64_t count) { rejectedSamples_ = count; }

 private:
  std::size_t index(int x, int y) const { return rect_.index(x, y); }
  void addMoments(std::size_t i, const DVec3& radiance, double weight);

  TileRect rect_;
  std::vector<DVec3> weightedSum_;
  std::vector<double> weightSum_;
  // Sums of w^2 L^2, w^2 L and w^2, present only after keepMoments().
  std::vector<DVec3> squaredWeightedSquares_;
  std::vector<DVec3> squaredWeightedSum_;
  std::vector<double> squaredWeightSum_;
  std::uint64_t rejectedSamples_ = 0;
};

/// The image of a window of the full frame (all of it unless cropped). Tiles
/// and pixels are addressed in full-frame coordinates, so a pixel's samples,
/// and so its value, do not depend on the window.
class Film {
 public:
  Film(int width, int height) : Film(TileRect{0, 0, width, height}) {}
  explicit Film(const TileRect& window) : window_(window), image_(window.width(), window.height()) {}

  int width() const { return image_.width; }
  int height() const { return image_.height; }
  const TileRect& window() const { return window_; }
  /// Tiles of at most `size` x `size` pixels covering the window, row by row.
  std::vector<TileRect> tiles(int size) const;
  /// Writes the tile's resolved pixels. Tiles are disjoint, so threads may
  /// write different tiles at the same time.
  void writeTile(const FilmTile& tile);
  const Image& image() const { return image_; }
  Image takeImage() { return std::move(image_); }

 private:
  TileRect window_;
  Image image_;
};

}  // namespace penumbra
