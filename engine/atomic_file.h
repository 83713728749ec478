#pragma once
// Output files appear whole or not at all. Every writer of results (images,
// CSV reports, --stats JSON) writes to a temporary file beside the target and
// renames it over the target only once it is complete, so a crash, a full
// disk or an error half-way never leaves a truncated file or clobbers the
// previous one, and a reader never sees a file being written.
#include <filesystem>
#include <functional>
#include <span>
#include <string_view>

#include "engine/status.h"

namespace penumbra {

/// Runs `writer` on a fresh temporary path in the target's folder, flushes it
/// to disk and renames it over `target`. `writer` returns the reason alone on
/// failure ("disk full"); the Error returned here names the target:
/// "cannot write 'out.exr': disk full". The temporary is removed on every
/// failure, and exceptions thrown by `writer` are turned into an Error.
Status writeFileAtomically(const std::filesystem::path& target,
                           const std::function<Status(const std::filesystem::path& tempPath)>& writer);

/// What writeFileAtomically will need, checked before the work that makes
/// the content: the folder exists (it is made, with its parents, when it does
/// not), takes new files (a temporary is created there and removed), and
/// `target` itself is not a folder. The Error names the target and the fix.
Status prepareAtomicTarget(const std::filesystem::path& target);

/// Writes `bytes` as the whole content of `target`, atomically.
Status writeBytesAtomically(const std::filesystem::path& target, std::span<const unsigned char> bytes);

/// Writes `text` as the whole content of `target`, atomically; byte for
/// byte, with no newline translation.
Status writeTextAtomically(const std::filesystem::path& target, std::string_view text);

}  // namespace penumbra
