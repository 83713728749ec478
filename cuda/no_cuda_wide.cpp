// Built when the CUDA back end is off: the wide-layout tracers report "no device".
#include "cuda/traverse_wide.h"

namespace penumbra::cuda {

namespace {
constexpr const char* kNotCompiled = "CUDA support was not compiled in (PENUMBRA_CUDA=OFF)";
}

Result<std::vector<GpuHit>> traceClosestWide(const GpuWideBvh&, const std::vector<Ray>&, TraceScheduling) {
  return Error{kNotCompiled};
}

Result<std::vector<std::uint8_t>> traceAnyWide(const GpuWideBvh&, const std::vector<Ray>&, TraceScheduling) {
  return Error{kNotCompiled};
}

Result<TraceTiming> timeTraceWide(const GpuWideBvh&, const std::vector<Ray>&, TraceQuery, const TraceBenchOptions&) {
  return Error{kNotCompiled};
}

}  // namespace penumbra::cuda
