#pragma once
// Files a user names as input (scenes, meshes, images) are checked before
// they are read: a device such as /dev/zero or a FIFO would be read forever
// or block, and a file larger than its stated limit would be read whole
// into memory before anything could refuse it.
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "engine/status.h"

namespace penumbra {

/// The largest scene file read: meshes and images live in their own files,
/// so a scene's JSON is small; this bounds what reading it can cost.
inline constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t(256) << 20;
/// Mesh and image files: assimp and the image decoders hold the whole file and
/// what they build from it (several times its size) in memory at once.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t(4) << 30;
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t(4) << 30;

/// A regular file (symbolic links followed) of at most maxBytes, or an Error
/// "FILE: the WHAT ..." that says what the path is instead and what to do
/// (`tooLargeFix` for a file over the limit).
Status checkInputFile(const std::filesystem::path& file, std::string_view what, std::uintmax_t maxBytes,
                      std::string_view tooLargeFix = {});

}  // namespace penumbra
