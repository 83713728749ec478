#pragma once
// The Embree view of an engine::Scene: triangle meshes read in place (shared
// buffers), instances of meshes used more than once, the scene's polygons
// triangulated, and the analytic shapes as one user geometry. Tracing returns
// the small record Embree itself fills (RayHit); the full shading record
// (SurfaceHit) is resolved afterwards, only for the hits that need it.
//
// The Scene must outlive the EmbreeScene: Embree keeps pointers into the
// Scene's position and index arrays instead of copies.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "engine/status.h"

// Embree's handles, declared here so that including this header does not pull
// in the whole Embree API.
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;
struct RTCRay16;
struct RTCRayHit16;

namespace penumbra {

struct EmbreeCsg;  // the CSG trees' user geometry, raytrace/embree_csg.h

/// The rays intersect16 and occluded16 trace at once (Embree's widest
/// packet): the lanes of one 4x4 pixel block.
inline constexpr int kPacketWidth = 16;

/// What Embree reports for a hit, before any shading data is looked up. A
/// plain aggregate, so that arrays of them cost nothing to declare: the
/// queries below write every field, hit or miss.
struct RayHit {  // 36 bytes
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  float t;              // ray parameter of the hit; +inf on a miss
  std::uint32_t geomId;  // geometry in the top-level scene, or inside the instance's scene; kNone on a miss
  std::uint32_t primId;  // triangle within its geometry, or shape index
  std::uint32_t instId;  // the instance geometry in the top-level scene; kNone when not instanced
  float u, v;            // barycentrics of vertices 1 and 2 for triangles
  Vec3 ng;               // geometric normal as Embree reports it: not unit, instance space for instances

  static constexpr RayHit miss() { return {kInfinity, kNone, kNone, kNone, 0.0f, 0.0f, Vec3(0.0f)}; }
  bool hit() const { return geomId != kNone; }
};

/// Which part of the Scene a hit belongs to.
enum class SurfaceKind : std::uint8_t { Mesh, Polygon, Shape, Csg };

/// The shading record of a hit, in world space.
struct SurfaceHit {
  Vec3 p;         // the hit point
  Vec3 pError;    // bound on |p - exact point| per axis, for offsetRayOrigin
  Vec3 ng;        // unit geometric normal; the front side (CCW winding, outside of a solid)
  Vec3 ns;        // unit shading normal, in ng's hemisphere; ng when the surface is flat-shaded
  Vec2 uv;        // surface parameters (mesh uvs, or the triangle's barycentrics); for polygons and
                  // spheres only where the material has an image texture, else (0, 0)
  float t;        // ray parameter of p
  MaterialId material;
  bool frontFace;          // dot(ray.direction, ng) < 0
  SurfaceKind kind;
  std::uint32_t object;     // index into Scene::meshInstances, Scene::polygons, Scene::shapes or Scene::csgs
  std::uint32_t primitive;  // triangle within the mesh or polygon; 0 for shapes
};

/// Bytes held for ray tracing. Embree's figures come from its memory monitor,
/// which counts every allocation Embree makes on this scene's device.
struct EmbreeMemory {
  std::size_t embreeBytes = 0;      // held by Embree after the build: BVHs and its own bookkeeping
  std::size_t embreePeakBytes = 0;  // the most Embree held at once, during the build
  std::size_t ownBytes = 0;         // buffers this class made: polygon triangles, shape records, copies
  std::size_t sharedBytes = 0;      // the Scene's position and index arrays Embree reads in place

  std::size_t total() const { return embreeBytes + ownBytes + sharedBytes; }
};

/// Coherent rays (the camera rays of a pixel block) let Embree keep a packet
/// together deeper into the BVH; incoherent ones split into single rays sooner.
enum class Coherence : std::uint8_t { Coherent, Incoherent };

/// How Embree builds the scene.
struct EmbreeBuildOptions {
  /// Spheres under a similarity transform become Embree's own sphere
  /// primitives (raytrace/native_spheres.h) instead of user-geometry
  /// callbacks when the scene has at least this many of them; 0 forces them.
  /// Embree 3.13.5's sphere BVH traced slower than the callbacks below about
  /// a thousand spheres (bench/whitted.md, "Embree's native spheres").
  std::size_t nativeSphereMinimum = 1024;
};

class EmbreeScene {
 public:
  /// Builds the BVHs. Runs in the caller's TBB arena, so its thread limits apply.
  static Result<std::unique_ptr<EmbreeScene>> build(const Scene& scene, EmbreeBuildOptions options = {});
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Closest hit in (tMin, tMax). An invalid ray (see isValid) is counted and misses.
  bool intersect(const Ray& ray, RayHit& hit) const;
  /// Whether anything lies in (tMin, tMax). An invalid ray is counted and is not occluded.
  bool occluded(const Ray& ray) const;
  /// Sixteen rays at once; lanes with active[i] false are not traced and
  /// report a miss, as do invalid active rays (counted as for intersect).
  void intersect16(const Ray* rays, const bool* active, RayHit* hits,
                   Coherence coherence = Coherence::Coherent) const;
  /// Always traced as incoherent rays (Embree's coherent occlusion packets can hang; see the .cpp).
  void occluded16(const Ray* rays, const bool* active, bool* occluded) const;

  /// The shading record of a hit that `ray` produced; hit.hit() must be true.
  SurfaceHit surface(const Ray& ray, const RayHit& hit) const;

  const Scene& scene() const { return *scene_; }
  EmbreeMemory memory() const;
  /// Rays refused since the build: NaN or infinite parts, no direction,
  /// tMin > tMax, or coordinates beyond Embree's 1e18. They never reach Embree.
  std::uint64_t invalidRays() const { return invalidRays_.load(std::memory_order_relaxed); }
  /// Triangles Embree holds (instanced meshes once) and triangles as rays see them.
  std::size_t uniqueTriangles() const { return uniqueTriangles_; }
  std::size_t instancedTriangles() const { return instancedTriangles_; }
  /// Analytic spheres traced as Embree's sphere primitives (EmbreeBuildOptions::nativeSphereMinimum).
  std::size_t nativeSphereCount() const;
  /// The top-level Embree scene, for benchmarks that trace it with bare Embree calls.
  RTCScene rtcScene() const { return top_; }

  struct ShapeGeometry;  // the user geometry's data, defined in embree_shapes.h

 private:
  EmbreeScene(const Scene& scene, EmbreeBuildOptions options);
  Status buildAll();
  Status addMeshes();
  Status addPolygons();
  Status addShapes();
  Status addCsgs();  // in embree_csg.cpp
  Status checkDevice(const char* what);
  std::size_t shapeBytes() const;
  /// Fills an Embree packet from the active rays and marks the lanes to trace; returns their count.
  int loadPacket(const Ray* rays, const bool* active, RTCRay16& out, int* valid) const;
  static void storeHits(const RTCRayHit16& packet, RayHit* hits);

  SurfaceHit meshSurface(const Ray& ray, const RayHit& hit, std::uint32_t instance) const;
  SurfaceHit polygonSurface(const Ray& ray, const RayHit& hit) const;
  SurfaceHit shapeSurface(const Ray& ray, const RayHit& hit) const;
  SurfaceHit csgSurface(const Ray& ray, const RayHit& hit) const;  // in embree_csg.cpp

  struct Callbacks;  // Embree's error and memory-monitor callbacks, in embree_scene.cpp
  friend struct Callbacks;

  /// What a top-level geometry id stands for.
  struct TopGeometry {
    SurfaceKind kind;
    std::uint32_t meshInstance;  // for SurfaceKind::Mesh
  };

  const Scene* scene_;
  EmbreeBuildOptions options_;
  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  std::vector<RTCScene> meshScenes_;  // per Scene::meshes entry; null where the mesh sits in top_ directly
  std::vector<TopGeometry> topGeometries_;

  // Polygons, triangulated into one world-space triangle geometry.
  std::vector<Vec3> polygonPositions_;             // padded for Embree's 16-byte loads
  std::vector<std::uint32_t> polygonIndices_;      // three per triangle
  std::vector<std::uint32_t> polygonOfTriangle_;   // per triangle: index into Scene::polygons
  std::vector<std::uint32_t> polygonFirstTriangle_;  // per polygon: its first triangle
  std::vector<Vec3> polygonNormals_;               // per polygon: Polygon::normal()
  std::uint32_t polygonGeometry_ = RayHit::kNone;

  std::unique_ptr<ShapeGeometry> shapes_;
  std::uint32_t shapeGeometry_ = RayHit::kNone;

  std::unique_ptr<EmbreeCsg> csgs_;
  std::uint32_t csgGeometry_ = RayHit::kNone;

  /// Padded copies of mesh positions that came without the padding Embree needs.
  std::vector<std::vector<Vec3>> paddedCopies_;

  std::size_t uniqueTriangles_ = 0;
  std::size_t instancedTriangles_ = 0;
  std::size_t sharedBytes_ = 0;

  std::mutex errorMutex_;
  std::string firstError_;  // the first message Embree reported
  std::atomic<std::int64_t> embreeBytes_{0};
  std::atomic<std::int64_t> embreePeakBytes_{0};
  mutable std::atomic<std::uint64_t> invalidRays_{0};
};

}  // namespace penumbra
