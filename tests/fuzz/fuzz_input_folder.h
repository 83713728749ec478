#pragma once
// A private folder the fuzz targets write their inputs into, and where the
// scene target finds the meshes and textures that fuzzed scenes name: the
// loader then resolves and reads them through its real code paths.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace penumbra::fuzz {

/// /dev/shm where it exists, so that an input written per execution costs no disk.
inline const std::filesystem::path& inputFolder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::filesystem::path dir = base / ("penumbra-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
  }();
  return folder;
}

/// Writes the bytes to NAME in the input folder and returns its path.
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = inputFolder() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 std::streamsize(size));
  return path;
}

}  // namespace penumbra::fuzz
