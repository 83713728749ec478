// The plain C++ part of cuda/jacobi.h: which devices a multi-GPU solve uses
// (over deviceCount()) and the precisions' names, built (and tested) without
// the CUDA back end as well.
#include <cstdlib>
#include <string>

#include "cuda/device.h"
#include "cuda/jacobi.h"

namespace penumbra::cuda {

namespace {

/// PENUMBRA_FORCE_GPUS as a count; 0 when unset or not a positive number.
int forcedFromEnvironment() {
  const char* text = std::getenv("PENUMBRA_FORCE_GPUS");
  if (!text || !*text) return 0;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  return (*end == '\0' && value > 0 && value <= 1024) ? int(value) : 0;
}

}  // namespace

Result<std::vector<int>> selectDevices(int gpus, int forceVirtualGpus) {
  if (gpus < 0) return Error{"the GPU count " + std::to_string(gpus) + " must not be negative"};
  const int visible = deviceCount();
  if (visible == 0) return Error{deviceDescription(0)};
  const int forced = forceVirtualGpus > 0 ? forceVirtualGpus : forcedFromEnvironment();
  if (forced > 0) {
    const int count = gpus == 0 ? forced : gpus;
    if (count > forced)
      return Error{"asked for " + std::to_string(count) + " GPUs but " + std::to_string(forced) +
                   " virtual GPUs are forced (PENUMBRA_FORCE_GPUS)"};
    return std::vector<int>(std::size_t(count), 0);
  }
  const int count = gpus == 0 ? visible : gpus;
  if (count > visible)
    return Error{"asked for " + std::to_string(count) + " GPUs but " + std::to_string(visible) +
                 " are visible (CUDA_VISIBLE_DEVICES chooses which)"};
  std::vector<int> devices(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) devices[std::size_t(i)] = i;
  return devices;
}

const char* matrixPrecisionName(MatrixPrecision precision) {
  switch (precision) {
    case MatrixPrecision::Float: return "float";
    case MatrixPrecision::Half: return "half";
    case MatrixPrecision::BFloat16: return "bf16";
  }
  return "?";
}

}  // namespace penumbra::cuda
