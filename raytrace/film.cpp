#include "raytrace/film.h"

#include <algorithm>

#include "engine/aov_layers.h"

namespace penumbra {

void FilmTile::reset(const TileRect& rect) {
  rect_ = rect;
  const std::size_t n = std::size_t(std::max(0, rect.width())) * std::size_t(std::max(0, rect.height()));
  weightedSum_.assign(n, DVec3(0.0));
  weightSum_.assign(n, 0.0);
  squaredWeightedSquares_.clear();
  squaredWeightedSum_.clear();
  squaredWeightSum_.clear();
  rejectedSamples_ = 0;
}

void FilmTile::keepMoments() {
  const std::size_t n = weightSum_.size();
  squaredWeightedSquares_.assign(n, DVec3(0.0));
  squaredWeightedSum_.assign(n, DVec3(0.0));
  squaredWeightSum_.assign(n, 0.0);
}

void FilmTile::addMoments(std::size_t i, const DVec3& radiance, double weight) {
  const double w2 = weight * weight;
  squaredWeightedSquares_[i] += w2 * radiance * radiance;
  squaredWeightedSum_[i] += w2 * radiance;
  squaredWeightSum_[i] += w2;
}

std::vector<std::span<std::byte>> FilmTile::sumBytes() {
  return {std::as_writable_bytes(std::span(weightedSum_)), std::as_writable_bytes(std::span(weightSum_)),
          std::as_writable_bytes(std::span(squaredWeightedSquares_)),
          std::as_writable_bytes(std::span(squaredWeightedSum_)), std::as_writable_bytes(std::span(squaredWeightSum_))};
}

std::vector<std::span<const std::byte>> FilmTile::sumBytes() const {
  return {std::as_bytes(std::span(weightedSum_)), std::as_bytes(std::span(weightSum_)),
          std::as_bytes(std::span(squaredWeightedSquares_)), std::as_bytes(std::span(squaredWeightedSum_)),
          std::as_bytes(std::span(squaredWeightSum_))};
}

Rgb FilmTile::pixel(int x, int y) const {
  const std::size_t i = index(x, y);
  if (weightSum_[i] == 0.0) return Rgb(0.0f);
  return Rgb(weightedSum_[i] / weightSum_[i]);
}

Rgb FilmTile::variance(int x, int y) const {
  if (squaredWeightSum_.empty()) return Rgb(0.0f);
  const std::size_t i = index(x, y);
  return weightedMeanVariance(weightedSum_[i], weightSum_[i], squaredWeightedSquares_[i], squaredWeightedSum_[i],
                              squaredWeightSum_[i]);
}

std::vector<TileRect> Film::tiles(int size) const {
  std::vector<TileRect> out;
  size = std::max(size, 1);
  for (int y = window_.y0; y < window_.y1; y += size)
    for (int x = window_.x0; x < window_.x1; x += size)
      out.push_back({x, y, std::min(x + size, window_.x1), std::min(y + size, window_.y1)});
  return out;
}

void Film::writeTile(const FilmTile& tile) {
  const TileRect& r = tile.rect();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) image_.at(x - window_.x0, y - window_.y0) = tile.pixel(x, y);
}

}  // namespace penumbra
