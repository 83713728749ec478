#pragma once
// A render checkpoint: the film's sums of a render stopped before its last
// sample pass (raytrace/renderer.h, RenderState), kept in a file beside its
// partial image so that `penumbra render --resume` continues it to the image
// an uninterrupted render makes, bit for bit.
//
// The file is engine/checkpoint_file.h's container of kind "render": the
// render's identity, header fields "window", "spp", "aovs" and "tiles", and
// the payload (per tile its rectangle, samples done, rejected samples and
// each sum array as a byte count and raw little-endian bytes: doubles, and
// floats for depth), checksummed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/checkpoint_file.h"
#include "engine/scene.h"
#include "engine/status.h"
#include "raytrace/renderer.h"

namespace penumbra {

/// Raised whenever the layout of the file or of the sums changes.
inline constexpr std::uint32_t kCheckpointVersion = 1;

/// (name, value) pairs, in a fixed order, that must be the same for a
/// render to continue another.
using RenderIdentity = CheckpointIdentity;

struct RenderCheckpoint {
  RenderIdentity identity;
  RenderState state;
};

/// Where a render writing `image` keeps its checkpoint: "IMAGE.penumbra-checkpoint".
std::filesystem::path checkpointFileFor(const std::filesystem::path& image);

/// Every setting that shapes the film's sums, as the image's metadata records
/// them (raytrace/render_metadata.h) less what only the display uses
/// (exposure, tone map), and the AOVs. Callers add what only they know (the
/// scene file's hash, its command-line overrides).
RenderIdentity renderIdentity(const Scene& scene, const RenderOptions& options);

/// Empty when the identities agree; otherwise an Error naming each setting
/// that differs, with both values.
Status checkSameRender(const RenderIdentity& checkpoint, const RenderIdentity& now);

/// Written atomically (engine/atomic_file.h).
Status writeCheckpoint(const std::filesystem::path& file, const RenderCheckpoint& checkpoint);

/// The checkpoint in `file`; an Error that names the file and what is wrong
/// with it (not a checkpoint, another format version, truncated, corrupt).
Result<RenderCheckpoint> readCheckpoint(const std::filesystem::path& file);

}  // namespace penumbra
