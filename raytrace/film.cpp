#include "raytrace/film.h"

#include <algorithm>

namespace penumbra {

void FilmTile::reset(const TileRect& rect) {
  rect_ = rect;
  const std::size_t n = std::size_t(std::max(0, rect.width())) * std::size_t(std::max(0, rect.height()));
  weightedSum_.assign(n, DVec3(0.0));
  weightSum_.assign(n, 0.0);
  rejectedSamples_ = 0;
}

Rgb FilmTile::pixel(int x, int y) const {
  const std::size_t i = std::size_t(y - rect_.y0) * std::size_t(rect_.width()) + std::size_t(x - rect_.x0);
  if (weightSum_[i] == 0.0) return Rgb(0.0f);
  return Rgb(weightedSum_[i] / weightSum_[i]);
}

std::vector<TileRect> Film::tiles(int size) const {
  std::vector<TileRect> out;
  size = std::max(size, 1);
  for (int y = 0; y < image_.height; y += size)
    for (int x = 0; x < image_.width; x += size)
      out.push_back({x, y, std::min(x + size, image_.width), std::min(y + size, image_.height)});
  return out;
}

void Film::writeTile(const FilmTile& tile) {
  const TileRect& r = tile.rect();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) image_.at(x, y) = tile.pixel(x, y);
}

}  // namespace penumbra
