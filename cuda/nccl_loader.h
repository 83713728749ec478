#pragma once
// NCCL, loaded at run time (dlopen): the device machine may lack libnccl, and
// a program that links it would not start there. Include from cuda/ only.
#include <cuda_runtime_api.h>

#include <cstddef>
#include <string>

namespace penumbra::cuda {

/// The few NCCL entry points the multi-GPU Jacobi needs, as plain pointers.
/// Communicators are opaque; the data type is always float.
struct NcclApi {
  using Comm = void*;
  int (*commInitAll)(Comm* comms, int count, const int* devices) = nullptr;
  int (*commDestroy)(Comm comm) = nullptr;
  int (*allGatherFloat)(const void* send, void* receive, std::size_t count, Comm comm, cudaStream_t stream) = nullptr;
  int (*groupStart)() = nullptr;
  int (*groupEnd)() = nullptr;
  const char* (*errorString)(int result) = nullptr;
  int version = 0;
};

/// The library, loaded once per process; nullptr with `why` set when it can
/// not be (not installed, or missing a symbol). Sets NCCL_NVLS_ENABLE=0 in
/// the environment first: NVLink multicast stays off (and nothing here calls
/// cuMulticastCreate).
const NcclApi* loadNccl(std::string& why);

}  // namespace penumbra::cuda
