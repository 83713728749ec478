// Building the Embree scene from the Scene. Tracing is in embree_trace.cpp,
// surface records in embree_surface.cpp, the analytic shapes' user geometry
// in embree_shapes.cpp.
#include "raytrace/embree_scene.h"

#include <embree3/rtcore.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <mutex>
#include <new>

#include "engine/polygon_triangulate.h"
#include "engine/scene_references.h"
#include "raytrace/embree_csg.h"
#include "raytrace/embree_shapes.h"

namespace penumbra {

static_assert(sizeof(Vec3) == 12, "Embree reads positions as packed float3");
struct EmbreeScene::Callbacks {
  // Embree calls these from inside its own code: nothing may throw out of them.
  static void error(void* user, RTCError code, const char* message) noexcept {
    auto* self = static_cast<EmbreeScene*>(user);
    try {
      const std::lock_guard<std::mutex> lock(self->errorMutex_);  // builds report from many threads
      if (self->firstError_.empty())
        self->firstError_ = std::string(message ? message : "unknown error") + " (RTCError " + std::to_string(int(code)) + ")";
    } catch (...) {
      // Out of memory while recording the message: the error code still reaches checkDevice.
    }
  }
  static bool memory(void* user, ssize_t bytes, bool /*post*/) noexcept {
    auto* self = static_cast<EmbreeScene*>(user);
    const std::int64_t now = self->embreeBytes_.fetch_add(bytes, std::memory_order_relaxed) + bytes;
    std::int64_t peak = self->embreePeakBytes_.load(std::memory_order_relaxed);
    while (now > peak && !self->embreePeakBytes_.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
    }
    return true;  // never refuse: the figure is for reporting, not a budget
  }
};

namespace {

std::string meshName(const TriangleMesh& mesh, std::size_t index) {
  return mesh.name.empty() ? "mesh " + std::to_string(index) : "mesh \"" + mesh.name + "\"";
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene, EmbreeBuildOptions options) : scene_(&scene), options_(options) {}

EmbreeScene::~EmbreeScene() {
  if (top_) rtcReleaseScene(top_);
  for (RTCScene s : meshScenes_)
    if (s) rtcReleaseScene(s);
  if (device_) rtcReleaseDevice(device_);
}

Result<std::unique_ptr<EmbreeScene>> EmbreeScene::build(const Scene& scene, EmbreeBuildOptions options) {
  std::unique_ptr<EmbreeScene> es(new EmbreeScene(scene, options));
  try {
    if (Status s = es->buildAll(); !s) return s.error();
  } catch (const std::bad_alloc&) {
    return Error{"out of memory while building the ray-tracing acceleration structure"};
  }
  return Result<std::unique_ptr<EmbreeScene>>(std::move(es));
}

Status EmbreeScene::checkDevice(const char* what) {
  const RTCError code = rtcGetDeviceError(device_);
  const std::lock_guard<std::mutex> lock(errorMutex_);
  if (code == RTC_ERROR_NONE && firstError_.empty()) return {};
  std::string message = firstError_.empty() ? "RTCError " + std::to_string(int(code)) : firstError_;
  return Error{std::string("Embree failed while ") + what + ": " + message};
}

Status EmbreeScene::buildAll() {
  device_ = rtcNewDevice(nullptr);
  if (!device_)
    return Error{"Embree could not create a device (RTCError " + std::to_string(int(rtcGetDeviceError(nullptr))) +
                 "); is the CPU supported?"};
  rtcSetDeviceErrorFunction(device_, &Callbacks::error, this);
  rtcSetDeviceMemoryMonitorFunction(device_, &Callbacks::memory, this);
  top_ = rtcNewScene(device_);
  if (Status s = checkDevice("creating the scene"); !s) return s;

  if (Status s = checkSceneReferences(*scene_); !s) return s;
  if (Status s = addMeshes(); !s) return s;
  if (Status s = addPolygons(); !s) return s;
  if (Status s = addShapes(); !s) return s;
  if (Status s = addCsgs(); !s) return s;

  rtcCommitScene(top_);
  return checkDevice("building the top-level BVH");
}

Status EmbreeScene::addMeshes() {
  const Scene& scene = *scene_;
  const std::size_t meshCount = scene.meshes.size();
  std::vector<std::uint32_t> uses(meshCount, 0);
  std::vector<std::uint32_t> firstUse(meshCount, 0);
  for (std::size_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstance& mi = scene.meshInstances[i];
    if (uses[mi.mesh]++ == 0) firstUse[mi.mesh] = std::uint32_t(i);
  }

  // Per mesh: wrap the arrays Embree will read (not copy them) in a geometry.
  std::vector<bool> direct(meshCount, false);
  meshScenes_.assign(meshCount, nullptr);
  auto makeGeometry = [&](std::size_t m) -> RTCGeometry {
    const TriangleMesh& mesh = scene.meshes[m];
    const Vec3* positions = mesh.positions.data();
    if (mesh.positions.capacity() <= mesh.positions.size()) {
      // Embree loads vertices 16 bytes at a time, reading 4 bytes past the last
      // one; without that slack we must copy rather than read past the array.
      spdlog::warn("{} was not padded for Embree (TriangleMesh::padForEmbree); copying its positions",
                   meshName(mesh, m));
      std::vector<Vec3> copy;
      copy.reserve(mesh.positions.size() + 1);
      copy.assign(mesh.positions.begin(), mesh.positions.end());
      paddedCopies_.push_back(std::move(copy));
      positions = paddedCopies_.back().data();
    }
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, positions, 0, sizeof(Vec3),
                               mesh.vertexCount());
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                               3 * sizeof(std::uint32_t), mesh.triangleCount());
    rtcCommitGeometry(g);
    return g;
  };

  for (std::size_t m = 0; m < meshCount; ++m) {
    const TriangleMesh& mesh = scene.meshes[m];
    if (uses[m] == 0 || mesh.triangleCount() == 0) continue;
    sharedBytes_ += mesh.positions.size() * sizeof(Vec3) + mesh.indices.size() * sizeof(std::uint32_t);
    uniqueTriangles_ += mesh.triangleCount();
    // One identity instance: the triangles go straight into the top level,
    // saving the instance's extra BVH level. Otherwise the mesh gets one BVH
    // of its own that every instance references.
    direct[m] = uses[m] == 1 && scene.meshInstances[firstUse[m]].worldFromObject.isIdentity();
    if (!direct[m]) {
      meshScenes_[m] = rtcNewScene(device_);
      RTCGeometry g = makeGeometry(m);
      rtcAttachGeometryByID(meshScenes_[m], g, 0);
      rtcReleaseGeometry(g);
      rtcCommitScene(meshScenes_[m]);
      if (Status s = checkDevice(("building the BVH of " + meshName(mesh, m)).c_str()); !s) return s;
    }
  }

  for (std::size_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstance& mi = scene.meshInstances[i];
    const TriangleMesh& mesh = scene.meshes[mi.mesh];
    if (mesh.triangleCount() == 0) continue;
    instancedTriangles_ += mesh.triangleCount();
    RTCGeometry g;
    if (direct[mi.mesh]) {
      g = makeGeometry(mi.mesh);
    } else {
      g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(g, meshScenes_[mi.mesh]);
      rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &mi.worldFromObject.m[0][0]);
      rtcCommitGeometry(g);
    }
    const std::uint32_t id = std::uint32_t(topGeometries_.size());
    rtcAttachGeometryByID(top_, g, id);
    rtcReleaseGeometry(g);
    topGeometries_.push_back({SurfaceKind::Mesh, std::uint32_t(i)});
  }
  return checkDevice("adding the meshes");
}

Status EmbreeScene::addPolygons() {
  const Scene& scene = *scene_;
  if (scene.polygons.empty()) return {};
  polygonFirstTriangle_.reserve(scene.polygons.size());
  polygonNormals_.reserve(scene.polygons.size());
  std::size_t skipped = 0;
  for (std::size_t k = 0; k < scene.polygons.size(); ++k) {
    const Polygon& polygon = scene.polygons[k];
    polygonFirstTriangle_.push_back(std::uint32_t(polygonOfTriangle_.size()));
    polygonNormals_.push_back(polygon.vertices.size() >= 3 ? polygon.normal() : Vec3(0.0f));
    if (polygon.vertices.size() < 3 || !isFinite(polygonNormals_.back())) {
      ++skipped;
      continue;
    }
    const std::uint32_t base = std::uint32_t(polygonPositions_.size());
    polygonPositions_.insert(polygonPositions_.end(), polygon.vertices.begin(), polygon.vertices.end());
    for (const std::array<std::uint32_t, 3>& tri : triangulatePolygon(polygon.vertices)) {
      polygonIndices_.insert(polygonIndices_.end(), {base + tri[0], base + tri[1], base + tri[2]});
      polygonOfTriangle_.push_back(std::uint32_t(k));
    }
  }
  if (skipped > 0) spdlog::warn("skipped {} degenerate polygon(s) (fewer than 3 vertices or no area)", skipped);
  if (polygonOfTriangle_.empty()) return {};
  polygonPositions_.reserve(polygonPositions_.size() + 1);  // Embree's padding, as for meshes

  RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, polygonPositions_.data(), 0,
                             sizeof(Vec3), polygonPositions_.size());
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, polygonIndices_.data(), 0,
                             3 * sizeof(std::uint32_t), polygonOfTriangle_.size());
  rtcCommitGeometry(g);
  polygonGeometry_ = std::uint32_t(topGeometries_.size());
  rtcAttachGeometryByID(top_, g, polygonGeometry_);
  rtcReleaseGeometry(g);
  topGeometries_.push_back({SurfaceKind::Polygon, 0});
  uniqueTriangles_ += polygonOfTriangle_.size();
  instancedTriangles_ += polygonOfTriangle_.size();
  return checkDevice("adding the polygons");
}

EmbreeMemory EmbreeScene::memory() const {
  EmbreeMemory m;
  m.embreeBytes = std::size_t(std::max<std::int64_t>(0, embreeBytes_.load()));
  m.embreePeakBytes = std::size_t(std::max<std::int64_t>(0, embreePeakBytes_.load()));
  m.ownBytes = polygonPositions_.capacity() * sizeof(Vec3) + polygonIndices_.capacity() * sizeof(std::uint32_t) +
               polygonOfTriangle_.capacity() * sizeof(std::uint32_t) +
               polygonFirstTriangle_.capacity() * sizeof(std::uint32_t) + polygonNormals_.capacity() * sizeof(Vec3) +
               topGeometries_.capacity() * sizeof(TopGeometry) + shapeBytes() +
               (csgs_ ? csgs_->bytes() : 0);
  for (const std::vector<Vec3>& c : paddedCopies_) m.ownBytes += c.capacity() * sizeof(Vec3);
  m.sharedBytes = sharedBytes_;
  return m;
}

}  // namespace penumbra
