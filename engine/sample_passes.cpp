#include "engine/sample_passes.h"

#include <algorithm>

namespace penumbra {

std::vector<std::pair<std::uint32_t, std::uint32_t>> samplePasses(std::uint32_t samplesPerPixel) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> passes;
  std::uint32_t begin = 0, size = 1;
  while (begin < samplesPerPixel) {
    const std::uint32_t end = begin + std::min(size, samplesPerPixel - begin);
    passes.emplace_back(begin, end);
    begin = end;
    // 1, 1, 2, 4, ...: after the first pass each doubles the samples so far.
    if (passes.size() > 1) size = std::min(size * 2, kMaxPassSamples);
  }
  return passes;
}

}  // namespace penumbra
