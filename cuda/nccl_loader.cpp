#include "cuda/nccl_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

namespace penumbra::cuda {

namespace {

// NCCL's ABI for the calls used here (nccl.h, stable across 2.x): results and
// data types are C enums (int), ncclFloat32 = 7, communicators pointers.
constexpr int kNcclFloat32 = 7;

using CommInitAllFn = int (*)(void**, int, const int*);
using CommDestroyFn = int (*)(void*);
using AllGatherFn = int (*)(const void*, void*, std::size_t, int, void*, cudaStream_t);
using GroupFn = int (*)();
using ErrorStringFn = const char* (*)(int);
using VersionFn = int (*)(int*);

AllGatherFn allGather = nullptr;

int allGatherFloat(const void* send, void* receive, std::size_t count, NcclApi::Comm comm, cudaStream_t stream) {
  return allGather(send, receive, count, kNcclFloat32, comm, stream);
}

struct Loaded {
  NcclApi api;
  bool ok = false;
  std::string why;
};

Loaded load() {
  Loaded out;
  // Before NCCL reads its environment (at communicator creation): no NVLink SHARP/multicast.
  setenv("NCCL_NVLS_ENABLE", "0", 1);
  void* library = nullptr;
  for (const char* name : {"libnccl.so.2", "libnccl.so"}) {
    library = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (library) break;
  }
  if (!library) {
    const char* error = dlerror();
    out.why = std::string("libnccl not loadable: ") + (error ? error : "not found");
    return out;
  }
  const auto symbol = [&](const char* name) -> void* {
    void* p = dlsym(library, name);
    if (!p && out.why.empty()) out.why = std::string("libnccl lacks ") + name;
    return p;
  };
  out.api.commInitAll = reinterpret_cast<CommInitAllFn>(symbol("ncclCommInitAll"));
  out.api.commDestroy = reinterpret_cast<CommDestroyFn>(symbol("ncclCommDestroy"));
  allGather = reinterpret_cast<AllGatherFn>(symbol("ncclAllGather"));
  out.api.groupStart = reinterpret_cast<GroupFn>(symbol("ncclGroupStart"));
  out.api.groupEnd = reinterpret_cast<GroupFn>(symbol("ncclGroupEnd"));
  out.api.errorString = reinterpret_cast<ErrorStringFn>(symbol("ncclGetErrorString"));
  const auto version = reinterpret_cast<VersionFn>(symbol("ncclGetVersion"));
  if (!out.why.empty()) return out;  // the library stays loaded; it is small and loaded once
  out.api.allGatherFloat = allGatherFloat;
  version(&out.api.version);
  out.ok = true;
  return out;
}

}  // namespace

const NcclApi* loadNccl(std::string& why) {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load(); });
  why = loaded.why;
  return loaded.ok ? &loaded.api : nullptr;
}

}  // namespace penumbra::cuda
