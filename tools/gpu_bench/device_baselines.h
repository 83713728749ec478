#pragma once
// The two ceilings the Jacobi kernel is measured against, taken on the card
// in the same run: device-to-device copy bandwidth and cuBLAS SGEMM of an
// n x n matrix with an n x 3 one. Plain C++ header; device_baselines.cu.
#include <cstddef>
#include <string>

namespace penumbra::cuda {

/// GB/s (1e9 bytes) counting bytes read plus bytes written, median of repeats; <= 0 on failure.
double measureCopyBandwidth(std::size_t bytes, std::string& error);

/// Milliseconds of one cublasSgemm of a random n x n F with an n x 3 B (median); <= 0 on
/// failure or without cuBLAS (error says which).
double measureSgemmMs(std::size_t n, std::string& error);

}  // namespace penumbra::cuda
