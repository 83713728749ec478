#pragma once
// Generated triangle scenes for validating and timing the GPU traversal
// against Embree: a random soup (overlapping, intersecting, of all sizes and
// orientations) and a closed bumpy sphere whose triangles share every edge
// (where watertightness matters). Plain C++; the same scenes feed the unit
// tests and tools/gpu_bench/gpu_validate.cpp.
#include <cstddef>
#include <cstdint>

#include "engine/scene.h"

namespace penumbra::cuda {

/// `count` independent triangles in [-1, 1]^3, edge lengths from 0.002 to 0.5.
Scene makeTriangleSoupScene(std::size_t count, std::uint64_t seed);

/// A UV sphere of radius about 1, displaced by smooth bumps, with at least
/// `minTriangles` triangles; one identity mesh instance. A camera looks at it.
Scene makeBumpySphereScene(std::size_t minTriangles);

}  // namespace penumbra::cuda
