// Mesh import through assimp and the project's own checks. The first byte
// picks the format the file is named as (assimp chooses its reader by the
// extension first), the rest is the file.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "engine/diagnostics.h"
#include "engine/mesh_import.h"
#include "fuzz_input_folder.h"

namespace {
constexpr std::array<const char*, 4> kExtensions{".obj", ".ply", ".gltf", ".glb"};
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);  // warnings are the loader's business, not a finding
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string name = std::string("mesh") + kExtensions[data[0] % kExtensions.size()];
  const auto file = penumbra::fuzz::writeInput(name, data + 1, size - 1);
  penumbra::Diagnostics diagnostics;
  try {
    penumbra::MeshImportOptions options;
    options.resolveMaterial = [](const std::string&) { return std::optional<std::uint32_t>(); };
    (void)penumbra::importMesh(file, penumbra::SourceLocation{"scene.json", 1, 1}, diagnostics, options);
  } catch (const penumbra::InputError&) {
    // Refusing a broken file is the expected outcome.
  }
  return 0;
}
