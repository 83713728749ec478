// The CUDA backend of the wavefront renderer: device memory and one thin
// kernel per stage (one thread per work item; the work is in
// cuda/wavefront_stages.h). Each launch is timed with a pair of events; the
// schedule (cuda/wavefront_driver.h) reads the queue counters back after the
// stages that fill queues, so every launch knows its size.
#include <cuda_runtime_api.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"
#include "cuda/wavefront_driver.h"

namespace penumbra::cuda {

namespace {

constexpr int kThreadsPerBlock = 128;

template <class Stage>
__global__ void __launch_bounds__(kThreadsPerBlock) stageKernel(const Stage stage, std::uint32_t count) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < count) stage(i);
}

class DeviceBackend {
 public:
  template <class T>
  using Buffer = DeviceBuffer<T>;

  DeviceBackend() = default;
  DeviceBackend(const DeviceBackend&) = delete;
  DeviceBackend& operator=(const DeviceBackend&) = delete;
  Status init() {
    if (Status s = start_.create(); !s) return s;
    return stop_.create();
  }

  template <class T>
  Status reserve(Buffer<T>& b, std::size_t n) {
    if (b.size() >= n) return {};
    return b.allocate(n);
  }
  template <class T>
  T* data(Buffer<T>& b) {
    return b.data();
  }
  template <class T>
  Status copyIn(Buffer<T>& b, const std::vector<T>& host) {
    if (host.empty()) return {};
    if (Status s = reserve(b, host.size()); !s) return s;
    CUDA_CHECK(cudaMemcpy(b.data(), host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice));
    return {};
  }
  template <class T>
  Status copyOut(Buffer<T>& b, std::size_t n, std::vector<T>& host) {
    host.resize(n);
    if (n == 0) return {};
    CUDA_CHECK(cudaMemcpy(host.data(), b.data(), n * sizeof(T), cudaMemcpyDeviceToHost));
    return {};
  }
  template <class Stage>
  Status launch(const char* name, std::uint32_t count, const Stage& stage) {
    if (count == 0) return {};
    const unsigned blocks = (count + kThreadsPerBlock - 1) / kThreadsPerBlock;
    CUDA_CHECK(cudaEventRecord(start_.get()));
    stageKernel<Stage><<<blocks, kThreadsPerBlock>>>(stage, count);
    CUDA_CHECK_LAUNCH(stageKernel);
    CUDA_CHECK(cudaEventRecord(stop_.get()));
    CUDA_CHECK(cudaEventSynchronize(stop_.get()));
    float ms = 0.0f;
    CUDA_CHECK(cudaEventElapsedTime(&ms, start_.get(), stop_.get()));
    stageMs[name] += double(ms);
    return {};
  }

  std::map<std::string, double> stageMs;

 private:
  DeviceEvent start_;
  DeviceEvent stop_;
};

/// The scene's arrays on the device, each uploaded once.
class DeviceScene {
 public:
  Status upload(const WavefrontScene& scene) {
    view_ = bindSceneView(scene, [this](const auto& v) { return place(v); });
    return status_;
  }
  const SceneView& view() const { return view_; }

 private:
  template <class T>
  const T* place(const std::vector<T>& host) {
    if (host.empty() || !status_) return nullptr;
    auto buffer = std::make_shared<DeviceBuffer<T>>();
    if (Status s = buffer->upload(host); !s) {
      status_ = s;
      return nullptr;
    }
    keep_.push_back(buffer);
    return buffer->data();
  }

  SceneView view_;
  Status status_;
  std::vector<std::shared_ptr<void>> keep_;
};

}  // namespace

namespace {

/// A GPU with the scene uploaded once and its wave buffers, for every band
/// and pass it takes; the calling thread's current device is set first,
/// since each worker runs on threads of its own.
class DeviceWorker final : public WavefrontWorker {
 public:
  DeviceWorker(int device, const WorkerSetup& setup) : device_(device), setup_(setup) {}
  Status init(const WavefrontScene& scene) {
    CUDA_CHECK(cudaSetDevice(device_));
    if (Status s = scene_.upload(scene); !s) return s;
    if (Status s = backend_.init(); !s) return s;
    driver_ = std::make_unique<WavefrontDriver<DeviceBackend>>(backend_, scene_.view(), setup_);
    return {};
  }
  Status run(WavefrontFilm& film, const SampleSpan& span, const WaveHooks& hooks) override {
    CUDA_CHECK(cudaSetDevice(device_));
    return driver_->run(film, span, hooks);
  }
  Status store() override {
    CUDA_CHECK(cudaSetDevice(device_));
    return driver_->store();
  }
  WavefrontFigures figures() const override { return driver_->figures(); }
  std::string device() const override { return deviceDescription(device_); }

 private:
  int device_;
  WorkerSetup setup_;
  DeviceScene scene_;
  DeviceBackend backend_;
  std::unique_ptr<WavefrontDriver<DeviceBackend>> driver_;
};

}  // namespace

Result<std::unique_ptr<WavefrontWorker>> makeDeviceWorker(const WavefrontScene& scene, int device,
                                                          const WorkerSetup& setup) {
  if (device < 0 || device >= deviceCount()) return Error{"--device cuda: " + deviceDescription(device)};
  auto worker = std::make_unique<DeviceWorker>(device, setup);
  if (Status s = worker->init(scene); !s) return s.error();
  return std::unique_ptr<WavefrontWorker>(std::move(worker));
}

}  // namespace penumbra::cuda
