// What the CUDA runtime sees. The runtime is linked statically and loads the
// driver itself, so a machine with no driver or no GPU answers with an error
// code, which becomes "0 devices" here rather than a failure to start.
#include <cstdio>
#include <string>

#include <cuda_runtime_api.h>

#include "cuda/device.h"

namespace penumbra::cuda {

namespace {

/// The count, or the runtime's reason for having none.
cudaError_t queryDeviceCount(int& count) {
  count = 0;
  const cudaError_t status = cudaGetDeviceCount(&count);
  if (status != cudaSuccess) {
    count = 0;
    (void)cudaGetLastError();  // clear it, so that it does not resurface at the next call
  }
  return status;
}

}  // namespace

int deviceCount() {
  int count = 0;
  queryDeviceCount(count);
  return count;
}

std::string deviceDescription(int device) {
  int count = 0;
  const cudaError_t status = queryDeviceCount(count);
  if (status != cudaSuccess) {
    return std::string("no usable CUDA device (") + cudaGetErrorString(status) + ", " + cudaGetErrorName(status) + ")";
  }
  if (device < 0 || device >= count) {
    return "no CUDA device " + std::to_string(device) + " (" + std::to_string(count) + " visible)";
  }
  cudaDeviceProp properties{};
  const cudaError_t query = cudaGetDeviceProperties(&properties, device);
  if (query != cudaSuccess) {
    (void)cudaGetLastError();
    return "CUDA device " + std::to_string(device) + " could not be queried (" + cudaGetErrorString(query) + ")";
  }
  char text[512];
  std::snprintf(text, sizeof(text), "%s, sm_%d%d, %d SMs, %.1f GiB", properties.name, properties.major,
                properties.minor, properties.multiProcessorCount,
                double(properties.totalGlobalMem) / double(1ull << 30));
  return text;
}

bool compiledWithCuda() { return true; }

}  // namespace penumbra::cuda
