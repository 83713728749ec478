#include "cuda/check.h"

#include <string_view>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace penumbra::cuda {

namespace {

/// The build maps __FILE__ to the repository's path ("cuda/smoke.cu"), but a
/// compiler launcher may hand the compiler relative paths ("../cuda/smoke.cu").
std::string_view repositoryPath(std::string_view file) {
  const std::size_t at = file.rfind("/cuda/");
  return at == std::string_view::npos ? file : file.substr(at + 1);
}

std::string describe(cudaError_t status, const char* call, const char* file, int line) {
  return fmt::format("{}({}): {} failed: {} ({})", repositoryPath(file), line, call, cudaGetErrorString(status),
                     cudaGetErrorName(status));
}

}  // namespace

Error cudaCallError(cudaError_t status, const char* call, const char* file, int line) {
  return Error{describe(status, call, file, line)};
}

void logCudaCallError(cudaError_t status, const char* call, const char* file, int line) {
  spdlog::error("{}", describe(status, call, file, line));
}

}  // namespace penumbra::cuda
