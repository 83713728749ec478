// Built when the CUDA back end is off: the host wrappers report "no device".
#include "cuda/device.h"

namespace penumbra::cuda {

int deviceCount() { return 0; }
std::string deviceDescription(int) { return "CUDA support was not compiled in (PENUMBRA_CUDA=OFF)"; }
bool compiledWithCuda() { return false; }

}  // namespace penumbra::cuda
