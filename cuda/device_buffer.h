#pragma once
// Device memory owned like a std::vector and CUDA events owned like a
// unique_ptr: released when their owner goes, on every path out of a
// function that fails half way, every transfer checked. Include from
// cuda/*.cu and cuda/*.cpp only.
#include <cstddef>
#include <utility>
#include <vector>

#include "cuda/check.h"

namespace penumbra::cuda {

template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
  DeviceBuffer& operator=(DeviceBuffer&& other) noexcept {
    if (this != &other) {
      release();
      data_ = std::exchange(other.data_, nullptr);
      size_ = std::exchange(other.size_, 0);
    }
    return *this;
  }

  /// Room for `count` elements, contents undefined; what was held is freed first.
  Status allocate(std::size_t count) {
    release();
    if (count == 0) return {};
    void* memory = nullptr;
    CUDA_CHECK(cudaMalloc(&memory, count * sizeof(T)));
    data_ = static_cast<T*>(memory);
    size_ = count;
    return {};
  }

  Status upload(const std::vector<T>& host) {
    if (Status s = allocate(host.size()); !s) return s;
    if (host.empty()) return {};
    CUDA_CHECK(cudaMemcpy(data_, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice));
    return {};
  }

  /// Waits for the work queued before it (cudaMemcpy synchronises).
  Status download(std::vector<T>& host) const {
    host.resize(size_);
    if (size_ == 0) return {};
    CUDA_CHECK(cudaMemcpy(host.data(), data_, size_ * sizeof(T), cudaMemcpyDeviceToHost));
    return {};
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  void release() {
    if (data_) CUDA_CHECK_LOG(cudaFree(data_));
    data_ = nullptr;
    size_ = 0;
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// A CUDA event, destroyed with its owner; create() makes it on the current device.
class DeviceEvent {
 public:
  DeviceEvent() = default;
  ~DeviceEvent() { release(); }
  DeviceEvent(const DeviceEvent&) = delete;
  DeviceEvent& operator=(const DeviceEvent&) = delete;
  DeviceEvent(DeviceEvent&& other) noexcept : event_(std::exchange(other.event_, nullptr)) {}
  DeviceEvent& operator=(DeviceEvent&& other) noexcept {
    if (this != &other) {
      release();
      event_ = std::exchange(other.event_, nullptr);
    }
    return *this;
  }

  Status create(unsigned flags = cudaEventDefault) {
    release();
    CUDA_CHECK(cudaEventCreateWithFlags(&event_, flags));
    return {};
  }

  cudaEvent_t get() const { return event_; }

 private:
  void release() {
    if (event_) CUDA_CHECK_LOG(cudaEventDestroy(event_));
    event_ = nullptr;
  }

  cudaEvent_t event_ = nullptr;
};

}  // namespace penumbra::cuda
