// `penumbra info SCENE`: what a scene holds and roughly what it will cost.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "tools/penumbra/commands.h"

namespace penumbra::cli {
namespace {

// Embree's BVH for triangles takes roughly this many bytes per triangle
// (measured on the benchmark's 1M-triangle mesh; see bench/raycast.md).
constexpr double kEstimatedBvhBytesPerTriangle = 64.0;

std::string megabytes(double bytes) { return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0)); }

int runInfo(const std::string& file) {
  Diagnostics diagnostics;
  Result<Scene> loaded = loadScene(file, diagnostics);
  diagnostics.flush();
  if (!loaded) return reportError(loaded.error().message);
  const Scene& s = loaded.value();

  double meshBytes = 0;
  for (const TriangleMesh& m : s.meshes) meshBytes += double(m.memoryBytes());
  const double triangles = double(s.uniqueTriangleCount());
  const double polygonBytes = double(s.polygons.size()) * 2.0 * (3 * sizeof(Vec3) + 3 * sizeof(std::uint32_t));
  const Bounds3 b = s.bounds();

  fmt::print("scene        {}\n", file);
  fmt::print("camera       {}x{}, fov_y {:.2f} deg\n", s.camera.width, s.camera.height, s.camera.fovY * 180.0f / kPi);
  std::size_t csgLeaves = 0;
  for (const CsgTree& tree : s.csgs)
    for (const CsgNode& node : tree.nodes) csgLeaves += node.isLeaf() ? 1 : 0;
  fmt::print("objects      {} polygons, {} analytic shapes, {} CSG solids of {} leaves, {} mesh instances of {} "
             "meshes\n",
             s.polygons.size(), s.shapes.size(), s.csgs.size(), csgLeaves, s.meshInstances.size(), s.meshes.size());
  fmt::print("triangles    {} stored, {} seen through instances\n", s.uniqueTriangleCount(), s.instancedTriangleCount());
  fmt::print("lights       {} point, {} spot, {} directional, emitters {}\n", s.lights.points.size(),
             s.lights.spots.size(), s.lights.directionals.size(), s.hasEmitters() ? "yes" : "none");
  if (!b.empty())
    fmt::print("bounds       [{:.4g}, {:.4g}, {:.4g}] .. [{:.4g}, {:.4g}, {:.4g}]\n", b.lower.x, b.lower.y, b.lower.z,
               b.upper.x, b.upper.y, b.upper.z);
  fmt::print("materials    {}:", s.materials.size());
  for (const std::string& name : s.materialNames) fmt::print(" {}", name);
  fmt::print("\n");
  fmt::print("memory       {} geometry + ~{} BVH (estimated)\n", megabytes(meshBytes + polygonBytes),
             megabytes(triangles * kEstimatedBvhBytesPerTriangle));
  return 0;
}

}  // namespace

Runner addInfoCommand(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("info", "Print what a scene holds: counts, bounds, materials, estimated memory");
  cmd->add_option("scene", *file, "Scene file (penumbra/1 JSON)")->required()->check(CLI::ExistingFile);
  return [file](bool /*verbose*/) { return runInfo(*file); };
}

}  // namespace penumbra::cli
