#pragma once
// How much memory an allocation can still get, for the checks that refuse
// work before it starts rather than fail half-way with "out of memory".
#include <cstdint>
#include <optional>
#include <string>

namespace penumbra {

/// MemAvailable from /proc/meminfo (it counts reclaimable caches, which is
/// what an allocation can get), else the free pages sysconf reports;
/// nullopt where neither can be read.
std::optional<std::uint64_t> availableMemoryBytes();

/// "1.5 GiB", "12.0 MiB", "512 bytes": sizes in messages.
std::string readableBytes(std::uint64_t bytes);

}  // namespace penumbra
