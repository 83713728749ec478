#pragma once
// The one qualifier for code that runs on the CPU and in CUDA kernels alike.
// Engine math (rays, bounds, shapes, sampling) is written once with it, so the
// Embree callbacks and the cuda/ kernels share every formula.
#if defined(__CUDACC__)
#define PN_HOST_DEVICE __host__ __device__
#define PN_DEVICE __device__
#else
#define PN_HOST_DEVICE
#define PN_DEVICE
#endif
