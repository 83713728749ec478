#pragma once
// Curves from scene-referred linear radiance to display-referred values in
// [0, 1], applied after exposure and before sRGB encoding when writing .png
// and .jpg. Linear formats (.exr, .hdr, .pfm) are written untouched.
#include "engine/math.h"
#include "engine/settings.h"

namespace penumbra {

/// Exposure in photographic stops: +1 doubles the radiance.
PN_HOST_DEVICE inline Rgb applyExposure(const Rgb& c, float stops) { return c * std::exp2(stops); }

PN_HOST_DEVICE inline float saturate(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); }

/// Keeps [0, 1] exactly and cuts everything brighter: right for scenes lit
/// to fit, and the only curve under which a written value can be read back.
PN_HOST_DEVICE inline float toneMapClamp(float x) { return saturate(x); }

/// x / (1 + x) per channel (Reinhard et al. 2002, without the white point):
/// never saturates, so highlights keep detail at the cost of contrast.
PN_HOST_DEVICE inline float toneMapReinhard(float x) {
  x = x > 0.0f ? x : 0.0f;
  return x / (1.0f + x);
}

/// Narkowicz's 2015 rational fit of the ACES filmic curve (RRT + ODT), per
/// channel: a toe in the shadows and a soft shoulder; 1.0 maps to about 0.80.
PN_HOST_DEVICE inline float toneMapAces(float x) {
  x = x > 0.0f ? x : 0.0f;
  constexpr float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  return saturate((x * (a * x + b)) / (x * (c * x + d) + e));
}

PN_HOST_DEVICE inline Rgb toneMap(ToneMap curve, const Rgb& c) {
  switch (curve) {
    case ToneMap::Reinhard: return Rgb(toneMapReinhard(c.x), toneMapReinhard(c.y), toneMapReinhard(c.z));
    case ToneMap::Aces: return Rgb(toneMapAces(c.x), toneMapAces(c.y), toneMapAces(c.z));
    case ToneMap::Clamp: break;
  }
  return Rgb(toneMapClamp(c.x), toneMapClamp(c.y), toneMapClamp(c.z));
}

}  // namespace penumbra
