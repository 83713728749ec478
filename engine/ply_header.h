#pragma once
// The PLY header is read and checked by us before assimp sees the file:
// assimp's reader hangs on some malformed headers and trusts the element
// counts, so a few bytes that declare 4 billion vertices would make it
// allocate for them. Every line must be one the format defines, and every
// element count must fit in the bytes that follow the header.
#include <filesystem>
#include <string>

#include "engine/diagnostics.h"

namespace penumbra {

/// Throws InputError at `where` naming `name` and the header's line when the
/// file starts with "ply" but its header is malformed or declares more
/// elements than the file can hold. Files that do not start with "ply" are
/// left to assimp.
void checkPlyHeader(const std::filesystem::path& file, const std::string& name, const SourceLocation& where);

}  // namespace penumbra
