#pragma once
// A linear-RGB float image, as the film resolves it and as the writers take it,
// with optional further layers (alpha, a render's AOVs) written beside it.
#include <string>
#include <vector>

#include "engine/math.h"

namespace penumbra {

/// Channels kept with an image: in an .exr they are more channels of the same
/// file; formats without such channels get them as files of their own
/// (engine/image_io.h).
struct ImageLayer {
  std::string name;                   // "alpha", "albedo", "normal", "depth", "variance"
  std::vector<std::string> channels;  // their names in an .exr: {"A"}, {"albedo.R", "albedo.G", "albedo.B"}, ...
  std::vector<float> values;          // width * height * channels.size(), interleaved, row 0 at the top
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;  // row-major, row 0 at the top
  std::vector<ImageLayer> layers;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), Rgb(0.0f)) {}
  Rgb& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const Rgb& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  /// The layer called `name`, or null.
  const ImageLayer* layer(const std::string& name) const {
    for (const ImageLayer& l : layers)
      if (l.name == name) return &l;
    return nullptr;
  }
};

}  // namespace penumbra
