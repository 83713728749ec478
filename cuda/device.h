#pragma once
// What the CUDA back end can see, asked from plain C++.
#include <string>

namespace penumbra::cuda {

/// Visible CUDA devices; 0 when there is no driver, no device or no CUDA build.
int deviceCount();
/// "NVIDIA H100 80GB HBM3, sm_90, 132 SMs, 79.1 GiB" or why there is none.
std::string deviceDescription(int device = 0);
bool compiledWithCuda();

}  // namespace penumbra::cuda
