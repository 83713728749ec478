#pragma once
// gpu_validate's radiosity sections: the raycast form factors traced on the
// GPU against the CPU raycast method (Embree), and the multi-GPU Jacobi
// (forced split on one device, and real splits where several GPUs are visible).
#include <string>

namespace penumbra::cuda::bench {

void formFactorRows(const std::string& sourceDir);
void multiGpuJacobiRows();

}  // namespace penumbra::cuda::bench
