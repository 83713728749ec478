// The scene loader on arbitrary text: JSON, the source map, every section's
// checks, and the meshes and textures a scene names (seed_files/ is copied
// beside the scene: tetrahedron.obj, quad.ply, square.gltf, checker.pfm).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include <spdlog/spdlog.h>

#include "engine/scene_loader.h"
#include "fuzz_input_folder.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);  // warnings are the loader's business, not a finding
  const std::filesystem::path seeds = PENUMBRA_FUZZ_SEED_FILES;
  for (const auto& entry : std::filesystem::directory_iterator(seeds))
    std::filesystem::copy_file(entry.path(), penumbra::fuzz::inputFolder() / entry.path().filename(),
                               std::filesystem::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  penumbra::Diagnostics diagnostics;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)penumbra::parseScene(text, penumbra::fuzz::inputFolder() / "scene.json", diagnostics);
  return 0;
}
