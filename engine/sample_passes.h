#pragma once
// The order in which a render takes its samples: passes over the whole image,
// so that a time limit or a cancellation stops at a whole pass. Both
// renderers use it (raytrace/renderer.cpp's tiles, cuda/'s waves), so a
// stopped render holds the same samples on either.
#include <cstdint>
#include <utility>
#include <vector>

namespace penumbra {

/// The passes of a render: [begin, end) ranges of sample indices covering
/// [0, samplesPerPixel), doubling from 1 up to kMaxPassSamples, so that a
/// whole image of a few samples comes first and a time limit or a
/// cancellation is met within one pass.
std::vector<std::pair<std::uint32_t, std::uint32_t>> samplePasses(std::uint32_t samplesPerPixel);

/// The most samples one pass takes: small enough that a time limit or a
/// cancellation is met soon after it is reached.
inline constexpr std::uint32_t kMaxPassSamples = 64;

}  // namespace penumbra
