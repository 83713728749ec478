#pragma once
// The engine's image as the API's: plain float arrays.
#include "api/penumbra.h"
#include "engine/image.h"

namespace penumbra::api {

inline Image toApiImage(const penumbra::Image& in) {
  Image out;
  out.width = in.width;
  out.height = in.height;
  out.rgb.reserve(in.pixels.size() * 3);
  for (const Rgb& p : in.pixels) out.rgb.insert(out.rgb.end(), {p.x, p.y, p.z});
  for (const ImageLayer& l : in.layers) out.aovs.push_back({l.name, int(l.channels.size()), l.values});
  return out;
}

}  // namespace penumbra::api
