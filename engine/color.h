#pragma once
// The sRGB transfer function (IEC 61966-2-1), between linear RGB as the
// renderer computes it and the encoded values that 8-bit display files hold.
#include <cmath>

#include "engine/math.h"

namespace penumbra {

/// Encodes one linear channel; the standard's piecewise curve, a straight
/// segment near black so the slope stays finite. Inputs are expected in
/// [0, 1] (tone map first); values outside follow the same formula.
PN_HOST_DEVICE inline float linearToSrgb(float linear) {
  if (linear <= 0.0031308f) return 12.92f * linear;
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

/// Decodes one sRGB-encoded channel in [0, 1] to linear.
PN_HOST_DEVICE inline float srgbToLinear(float encoded) {
  if (encoded <= 0.04045f) return encoded * (1.0f / 12.92f);
  return std::pow((encoded + 0.055f) * (1.0f / 1.055f), 2.4f);
}

PN_HOST_DEVICE inline Rgb linearToSrgb(const Rgb& c) {
  return Rgb(linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z));
}

PN_HOST_DEVICE inline Rgb srgbToLinear(const Rgb& c) {
  return Rgb(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
}

}  // namespace penumbra
