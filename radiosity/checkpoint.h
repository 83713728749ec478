#pragma once
// A radiosity checkpoint: where a stopped solve stands (solver.h,
// SolveStateView), kept in a file so that `penumbra radiosity --resume`
// continues it to the solution an uninterrupted solve reaches.
//
// What it holds: B per element and channel, the iteration, the seconds of
// solving, the report rows before the iteration, and for southwell the
// unshot radiosity. Not F: the mesh and the form factors are made again
// from the scene and the settings, which the identity pins (the scene
// file's hash, the settings that shape the mesh, F or the iteration), and
// the element count is checked against the checkpoint's.
//
// For --solver hierarchical it holds B of every node after each refinement
// pass and the last iteration's irradiance instead, and not the links: they
// are rebuilt from the scene and those B (hierarchical.h, HierarchicalState),
// and the rebuilt hierarchy's shape (a hash of each pass's node and link
// counts) is checked against the one recorded.
//
// The file is engine/checkpoint_file.h's container of kind "radiosity":
// header fields "solver", "iteration", "seconds", "reports", then
// "elements" and "unshot" (0 or 1), or for hierarchical "passes",
// "pass_done" (0 or 1) and "shape" (hex). Payload: B (elements x 3
// doubles) and the unshot radiosity when "unshot" is 1 (as many again); or
// per pass a node count (uint64) and B of its nodes, then the irradiance
// likewise; then per report row its iteration (int64), residual, unshot
// fraction and seconds (doubles).
#include <cstdint>
#include <filesystem>

#include "engine/checkpoint_file.h"
#include "engine/settings.h"
#include "engine/status.h"
#include "radiosity/hierarchical.h"
#include "radiosity/solver.h"

namespace penumbra {

/// Raised whenever the layout of the file changes.
inline constexpr std::uint32_t kRadiosityCheckpointVersion = 1;

struct RadiosityCheckpoint {
  CheckpointIdentity identity;
  std::string solver;  // settingName(SolverKind)
  SolveStart state;    // every solver but hierarchical
  HierarchicalState hierarchical;  // hierarchical
};

/// The settings that change the mesh, F or the iterates, by their scene keys
/// ("radiosity.max_element_edge"), and the seed. Not the tolerance and the
/// iteration limit: a solve may continue to a tighter tolerance or further.
/// Callers add what only they know (the scene file's hash, its overrides).
CheckpointIdentity radiosityIdentity(const RadiositySettings& settings, std::uint64_t seed);

/// Empty when the identities agree; otherwise an Error naming each setting
/// that differs, with both values, and the fix.
Status checkSameSolve(const CheckpointIdentity& checkpoint, const CheckpointIdentity& now);

/// Written atomically (engine/atomic_file.h).
Status writeRadiosityCheckpoint(const std::filesystem::path& file, const CheckpointIdentity& identity,
                                SolverKind solver, const SolveStateView& state);

Status writeRadiosityCheckpoint(const std::filesystem::path& file, const CheckpointIdentity& identity,
                                const HierarchicalState& state);

/// The checkpoint in `file`; an Error that names the file and what is wrong with it.
Result<RadiosityCheckpoint> readRadiosityCheckpoint(const std::filesystem::path& file);

}  // namespace penumbra
