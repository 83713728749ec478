// Built when the CUDA back end is off: the host wrappers report "no device".
#include "cuda/device.h"
#include "cuda/jacobi.h"
#include "cuda/smoke.h"
#include "cuda/traverse.h"
#include "cuda/wavefront_run.h"

namespace penumbra::cuda {

namespace {
constexpr const char* kNotCompiled = "CUDA support was not compiled in (PENUMBRA_CUDA=OFF)";
}

int deviceCount() { return 0; }
std::string deviceDescription(int) { return kNotCompiled; }
bool compiledWithCuda() { return false; }

Result<std::vector<float>> intersectSpheresOnDevice(const std::vector<Sphere>&, const std::vector<Ray>&) {
  return Error{kNotCompiled};
}

Result<std::vector<GpuHit>> traceClosest(const GpuBvh&, const std::vector<Ray>&, TraceScheduling) {
  return Error{kNotCompiled};
}

Result<std::vector<std::uint8_t>> traceAny(const GpuBvh&, const std::vector<Ray>&, TraceScheduling) {
  return Error{kNotCompiled};
}

Result<TraceTiming> timeTrace(const GpuBvh&, const std::vector<Ray>&, TraceQuery, const TraceBenchOptions&) {
  return Error{kNotCompiled};
}

struct OcclusionTracer::Impl {};
OcclusionTracer::OcclusionTracer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OcclusionTracer::~OcclusionTracer() = default;
int OcclusionTracer::device() const { return 0; }
double OcclusionTracer::kernelSeconds() const { return 0.0; }
std::uint64_t OcclusionTracer::raysTraced() const { return 0; }
Result<std::unique_ptr<OcclusionTracer>> OcclusionTracer::create(const GpuBvh&, int) { return Error{kNotCompiled}; }
Status OcclusionTracer::traceAny(std::span<const Ray>, std::vector<std::uint8_t>&) { return Error{kNotCompiled}; }

Result<std::unique_ptr<WavefrontWorker>> makeDeviceWorker(const WavefrontScene&, int, const WorkerSetup&) {
  return Error{std::string("--device cuda: ") + kNotCompiled + "; use --device cpu"};
}

Result<JacobiResult> solveJacobiOnDevice(const float*, std::size_t, const float*, const float*, const JacobiOptions&) {
  return Error{kNotCompiled};
}

}  // namespace penumbra::cuda
