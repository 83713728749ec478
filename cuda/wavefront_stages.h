#pragma once
// The wavefront renderer's stages, each a function of one work item (a path,
// a ray of a queue, a tree node, a shadow ray), written once for the kernels
// (cuda/wavefront.cu wraps each in a one-line kernel) and the host backend
// (cuda/wavefront_host.cpp runs them in loops).
//
// A wave is a batch of pixel samples. Its Whitted ray trees are traced level
// by level (breadth first) and shaded afterwards, because the CPU walks each
// tree depth first and draws the area-light random numbers of its nodes in
// that order: node, reflection subtree, refraction subtree. The tree's shape
// does not depend on those numbers (only shadows do), so once every level is
// traced, each node's rank in that order among the nodes that draw numbers
// is known (two passes over the levels), and its draws start at
// 4 + 3 * lightSamples * rank of its sample's stream (Pcg32::advance): the
// same numbers the CPU draws, sample by sample. Shadow-ray results go into a
// fixed slot per (node, light), and the per-pixel stage sums them in the
// CPU's order, so the float sums follow the same order too.
#include <cstdint>

//
// The tree's rules (children, shadow rays, transparent shadows) are
// shading/whitted_tree.h's, shared with raytrace/whitted.cpp.
#include "cuda/wavefront_view.h"
#include "engine/aov_layers.h"
#include "shading/media_stack.h"
#include "shading/whitted_tree.h"

namespace penumbra::cuda {

/// A slot in a queue: warp-aggregated on the device (one atomicAdd per warp
/// and counter: the lanes that reach it together with the same counter share
/// it), so a queue's counter sees a thirty-second of the traffic.
PN_HOST_DEVICE inline std::uint32_t atomicIncrement(std::uint32_t* counter) {
#if defined(__CUDA_ARCH__)
  const unsigned peers = __match_any_sync(__activemask(), reinterpret_cast<unsigned long long>(counter));
  const unsigned lane = threadIdx.x & 31u;
  const unsigned leader = unsigned(__ffs(peers)) - 1u;
  std::uint32_t base = 0;
  if (lane == leader) base = atomicAdd(counter, std::uint32_t(__popc(peers)));
  base = __shfl_sync(peers, base, int(leader));
  return base + std::uint32_t(__popc(peers & ((1u << lane) - 1u)));
#else
  return (*counter)++;  // the host backend runs every stage on one thread
#endif
}

/// Counters a wave's stages bump, zeroed before each wave.
enum WaveCounter : std::uint32_t {
  kNextQueue = 0,    // rays pushed into the next level's queue
  kShadowQueue,      // shadow rays emitted by the level being lit
  kShadowCrossings,  // closest-hit rays of transparent shadows
  kCutByDepth,
  kCutByWeight,
  kWaveCounterCount
};

/// One pixel sample of the wave.
struct PathState {
  Pcg32 rng;           // just after the camera's four draws
  float filterWeight;
  std::uint32_t root;  // its camera ray's node in level 0, kNoIndex when the sample is not taken
};

/// A ray waiting to be traced, with what its node inherits.
struct RayItem {
  Ray ray;
  Rgb weight;
  std::uint32_t path;
  MediaStack media;
};

enum NodeFlags : std::uint32_t { kNodeHit = 1, kNodeLit = 2, kNodeEmits = 4, kNodeFront = 8 };

/// A traced tree node: what shading found, and its children in the next level.
struct NodeRecord {
  std::uint32_t path;
  std::uint32_t flags;
  std::uint32_t reflection;  // index in the next level, kNoIndex
  std::uint32_t refraction;
  std::uint32_t subtreeShaded;  // nodes in its subtree (itself included) that draw area-light numbers
  std::uint32_t rank;           // such nodes before it in the CPU's depth-first order
  Rgb weight;        // throughput, absorption on the way here included
  Rgb emission;      // L_e when a front face of an emitter was hit
  Vec3 p, pError, ng, n, wo;  // the shading point, normals on the viewer's side
  Rgb diffuse;       // the reflectance the point is lit with (checkerboard resolved)
  std::uint32_t material;
};

struct ShadowItem {
  Ray ray;
  Rgb contribution;
  Vec3 target;         // the point aimed at, or the direction for a distant light
  std::uint32_t slot;  // where the result goes in the level's result array
  std::uint32_t towardsPoint;
};

/// Sample s = firstSample + j of pixel p of the rows [y0, y1) is path j * pixels + p.
struct WaveShape {
  std::uint32_t y0;
  std::uint32_t pixels;       // (y1 - y0) * width
  std::uint32_t firstSample;
  std::uint32_t samples;      // in this wave
  const std::uint8_t* refine; // per pixel: take the sample (adaptive rounds); null = every pixel
  std::uint32_t firstHits;    // 1: the samples count for the first-hit AOVs (not adaptive sampling's extra ones)
};

// ---------------------------------------------------------------- stages

struct GenerateCameraRays {
  SceneView scene;
  WaveShape wave;
  PathState* paths;
  RayItem* queue;
  std::uint32_t* counters;

  PN_HOST_DEVICE void operator()(std::uint32_t i) const {
    const std::uint32_t p = i % wave.pixels;
    const std::uint32_t s = wave.firstSample + i / wave.pixels;
    PathState& path = paths[i];
    path.root = kNoIndex;
    if (wave.refine && !wave.refine[p]) return;
    const std::uint32_t pixel = wave.y0 * scene.width + p;
    const std::uint32_t x = pixel % scene.width, y = pixel / scene.width;
    path.rng = pixelSampleRng(scene.seed, pixel, s);
    const Ray ray = cameraSampleWf(scene, x, y, s % scene.samplesPerPixel, path.rng, path.filterWeight);
    const std::uint32_t slot = atomicIncrement(&counters[kNextQueue]);
    path.root = slot;
    queue[slot].ray = ray;
    queue[slot].weight = Rgb(1.0f);
    queue[slot].path = i;
    queue[slot].media = MediaStack{};
  }
};

struct TraceClosest {
  SceneView scene;
  const RayItem* queue;
  WfHit* hits;
  PN_HOST_DEVICE void operator()(std::uint32_t i) const { hits[i] = sceneClosestHit(scene, queue[i].ray); }
};

/// Shades one traced node: emission, the shading point, and for Whitted its
/// reflected and refracted children, pushed into the next level's queue.
struct ShadeNodes {
  SceneView scene;
  const RayItem* queue;
  const WfHit* hits;
  NodeRecord* nodes;
  int depth;
  RayItem* next;  // null where no child can be traced (raycast, or depth == maxDepth)
  std::uint32_t* counters;

  PN_HOST_DEVICE std::uint32_t push(const Ray& ray, const Rgb& weight, std::uint32_t path,
                                    const MediaStack& media) const {
    if (maxComponent(weight) <= 0.0f) return kNoIndex;
    if (depth + 1 > scene.maxDepth) {
      atomicIncrement(&counters[kCutByDepth]);
      return kNoIndex;
    }
    if (maxComponent(weight) < scene.minWeight) {
      atomicIncrement(&counters[kCutByWeight]);
      return kNoIndex;
    }
    const std::uint32_t slot = atomicIncrement(&counters[kNextQueue]);
    next[slot].ray = ray;
    next[slot].weight = weight;
    next[slot].path = path;
    next[slot].media = media;
    return slot;
  }

  PN_HOST_DEVICE void operator()(std::uint32_t i) const {
    const RayItem& item = queue[i];
    NodeRecord& node = nodes[i];
    node.path = item.path;
    node.flags = 0;
    node.reflection = node.refraction = kNoIndex;
    node.subtreeShaded = 0;
    node.rank = 0;
    const WfHit& hit = hits[i];
    if (!hit.hit()) return;  // the background is black
    const WfSurface h = surfaceAt(scene, item.ray, hit);
    const Material& m = scene.materials[h.material];
    const bool whitted = scene.integrator == WfIntegrator::Whitted;

    Rgb weight = item.weight;
    const Rgb sigma = item.media.absorption();
    if (maxComponent(sigma) > 0.0f) {
      const float distance = h.t * glm::length(item.ray.direction);
      weight *= beerLambert(sigma, distance);
    }
    const float side = h.frontFace ? 1.0f : -1.0f;
    node.flags = kNodeHit;
    if (h.frontFace) node.flags |= kNodeFront;
    if (h.frontFace && m.isEmissive()) node.flags |= kNodeEmits;
    // raycast lights every hit; whitted only diffuse or glossy surfaces.
    if (!whitted || m.hasDiffuse() || m.hasSpecular()) node.flags |= kNodeLit;
    node.weight = weight;
    node.emission = m.emission;
    node.p = h.p;
    node.pError = h.pError;
    node.ng = side * h.ng;
    node.n = side * h.ns;
    node.wo = -glm::normalize(item.ray.direction);
    node.diffuse = m.diffuseAt(h.p, h.ng);  // the checkerboard resolved, as both CPU integrators do
    node.material = h.material;
    if (!whitted) return;

    spawnWhittedChildren(h, m, item.ray.direction, weight, item.media, scene.fresnel,
                         [&](bool refracted, const Ray& ray, const Rgb& w, const MediaStack& media) {
                           (refracted ? node.refraction : node.reflection) = push(ray, w, item.path, media);
                         });
  }
};

/// Bottom-up: the shaded nodes of each subtree (children's level already done).
struct CountShadedSubtrees {
  NodeRecord* nodes;
  const NodeRecord* next;  // null for the deepest level
  PN_HOST_DEVICE void operator()(std::uint32_t i) const {
    NodeRecord& n = nodes[i];
    std::uint32_t count = (n.flags & kNodeLit) ? 1u : 0u;
    if (n.reflection != kNoIndex) count += next[n.reflection].subtreeShaded;
    if (n.refraction != kNoIndex) count += next[n.refraction].subtreeShaded;
    n.subtreeShaded = count;
  }
};

/// Top-down: the children's depth-first ranks (reflection first, as the CPU's stack pops it first).
struct RankChildren {
  const NodeRecord* nodes;
  NodeRecord* next;
  PN_HOST_DEVICE void operator()(std::uint32_t i) const {
    const NodeRecord& n = nodes[i];
    const std::uint32_t after = n.rank + ((n.flags & kNodeLit) ? 1u : 0u);
    std::uint32_t reflected = 0;
    if (n.reflection != kNoIndex) {
      next[n.reflection].rank = after;
      reflected = next[n.reflection].subtreeShaded;
    }
    if (n.refraction != kNoIndex) next[n.refraction].rank = after + reflected;
  }
};

/// f cos(theta) for light arriving along wi at a node's shading point.
PN_HOST_DEVICE inline Rgb reflectedLight(const Material& m, const NodeRecord& n, const Vec3& wi) {
  return reflectedLight(m, n.n, n.ng, n.wo, wi);
}

/// One shadow ray per (lit node, light), in the CPU's light order; each
/// slot's result starts at zero and stays so unless its ray gets through.
struct EmitShadowRays {
  SceneView scene;
  const NodeRecord* nodes;
  const PathState* paths;
  Rgb* results;
  ShadowItem* shadows;
  std::uint32_t* counters;

  PN_HOST_DEVICE void emit(std::uint32_t slot, const NodeRecord& n, const LightContribution& c) const {
    results[slot] = Rgb(0.0f);
    if (!worthTracing(c)) return;
    const Vec3 origin = offsetRayOrigin(n.p, n.pError, n.ng, c.wi);
    const std::uint32_t q = atomicIncrement(&counters[kShadowQueue]);
    ShadowItem& item = shadows[q];
    item.target = c.target;
    item.ray = shadowRay(origin, item.target, c.towardsPoint);
    item.contribution = c.contribution;
    item.slot = slot;
    item.towardsPoint = c.towardsPoint ? 1u : 0u;
  }

  PN_HOST_DEVICE void operator()(std::uint32_t i) const {
    const NodeRecord& n = nodes[i];
    const std::uint32_t slots = scene.shadowSlots();
    std::uint32_t slot = i * slots;
    if (!(n.flags & kNodeLit)) {
      for (std::uint32_t k = 0; k < slots; ++k) results[slot + k] = Rgb(0.0f);
      return;
    }
    Material m = scene.materials[n.material];
    m.diffuse = n.diffuse;
    const auto reflected = [&](const Vec3& wi) { return reflectedLight(m, n, wi); };
    for (std::uint32_t k = 0; k < scene.lights.count(); ++k, ++slot)
      emit(slot, n, sampleDeltaLight(scene.lights, k, n.p, reflected));
    const std::uint32_t samples = scene.areaSamples();
    if (samples == 0) return;
    Pcg32 rng = paths[n.path].rng;
    rng.advance(std::uint64_t(scene.drawsPerShadedPoint()) * n.rank);
    const auto sampleArea = [this](const Vec3& p, float uSelect, Vec2 uPoint, AreaLightSample& out) {
      return sampleAreaLight(scene, p, uSelect, uPoint, out);
    };
    for (std::uint32_t k = 0; k < samples; ++k, ++slot) {
      const float uSelect = rng.nextFloat();
      const float ux = rng.nextFloat();
      const float uy = rng.nextFloat();
      emit(slot, n, sampleAreaLightSlot(sampleArea, n.p, uSelect, Vec2(ux, uy), int(samples), reflected));
    }
  }
};

/// Any-hit first; a blocked ray of a scene with glass then walks its
/// crossings (transparent shadows) with shading/whitted_tree.h's transparentShadow, as the CPU does.
struct TraceShadowRays {
  SceneView scene;
  const ShadowItem* shadows;
  Rgb* results;
  std::uint32_t* counters;

  PN_HOST_DEVICE Rgb crossings(const ShadowItem& s) const {
    if (!scene.anyTransmissive) return Rgb(0.0f);
    return transparentShadow(s.ray.origin, s.target, s.towardsPoint != 0, scene.materials, scene.fresnel,
                             [&](const Ray& ray, TreeSurface& surface) {
                               atomicIncrement(&counters[kShadowCrossings]);
                               const WfHit hit = sceneClosestHit(scene, ray);
                               if (!hit.hit()) return false;
                               surface = surfaceAt(scene, ray, hit);
                               return true;
                             });
  }

  PN_HOST_DEVICE void operator()(std::uint32_t i) const {
    const ShadowItem& s = shadows[i];
    if (!sceneAnyHit(scene, s.ray)) results[s.slot] = s.contribution;
    else if (scene.anyTransmissive) results[s.slot] = s.contribution * crossings(s);
  }
};

/// Per pixel: each of the wave's samples summed over its tree in the CPU's
/// depth-first order, then added to the film in order of the sample index,
/// with raytrace's FilmTile::addSample and AovTile::addSamples's sums.
struct AccumulateSamples {
  SceneView scene;
  WaveShape wave;
  const PathState* paths;
  NodeRecord* const* levels;   // per tree level
  Rgb* const* results;         // per tree level, shadowSlots() per node
  int levelCount;
  DVec3* weightedSum;          // per pixel of the rows
  double* weightSum;
  float* lowLuminance;         // per pixel, over the first round (adaptive sampling)
  float* highLuminance;
  std::uint32_t* rejected;     // per pixel: samples with NaN or infinite radiance or weight
  // The variance AOV's sums w^2 L^2, w^2 L, w^2; null when not asked for.
  DVec3* squaredWeightedSquares = nullptr;
  DVec3* squaredWeightedSum = nullptr;
  double* squaredWeightSum = nullptr;
  // The first-hit AOVs' sums (engine/aov_layers.h); null when not asked for or in adaptive sampling's extra round.
  double* firstHitWeight = nullptr;
  double* coverage = nullptr;
  DVec3* albedo = nullptr;
  DVec3* normal = nullptr;
  float* depth = nullptr;

  /// The camera ray's first hit, as raytrace/aov.cpp sums it: every sample
  /// with a finite filter weight counts, whatever its radiance.
  PN_HOST_DEVICE void addFirstHit(std::uint32_t p, const PathState& path) const {
    if (!std::isfinite(path.filterWeight)) return;
    const double w = double(path.filterWeight);
    firstHitWeight[p] += w;
    const NodeRecord& n = levels[0][path.root];
    if (!(n.flags & kNodeHit)) return;
    coverage[p] += w;
    albedo[p] += w * DVec3(aovAlbedo(scene.materials[n.material], n.diffuse));
    normal[p] += w * DVec3((n.flags & kNodeFront) ? n.n : -n.n);  // the front side, as the shading normal was
    depth[p] = glm::min(depth[p], glm::dot(n.p - scene.camera.eye, -scene.camera.back));
  }

  PN_HOST_DEVICE Rgb raycastRadiance(std::uint32_t root) const {
    const NodeRecord& n = levels[0][root];
    Rgb radiance(0.0f);
    if (!(n.flags & kNodeHit)) return radiance;
    if (n.flags & kNodeEmits) radiance += n.emission;
    const std::uint32_t slots = scene.shadowSlots();
    for (std::uint32_t k = 0; k < slots; ++k) radiance += results[0][root * slots + k];
    return radiance;
  }

  PN_HOST_DEVICE Rgb whittedRadiance(std::uint32_t root) const {
    constexpr int kStack = kWhittedMaxTreeDepth + 2;
    std::uint32_t stackLevel[kStack], stackNode[kStack];
    int size = 0;
    stackLevel[size] = 0;
    stackNode[size++] = root;
    const std::uint32_t slots = scene.shadowSlots();
    Rgb radiance(0.0f);
    while (size > 0) {
      --size;
      const std::uint32_t level = stackLevel[size], index = stackNode[size];
      const NodeRecord& n = levels[level][index];
      if (!(n.flags & kNodeHit)) continue;
      if (n.flags & kNodeEmits) radiance += n.weight * n.emission;
      if (n.flags & kNodeLit) {
        Rgb direct(0.0f);
        for (std::uint32_t k = 0; k < slots; ++k) direct += results[level][index * slots + k];
        radiance += n.weight * (direct + scene.ambient * n.diffuse);
      }
      if (n.refraction != kNoIndex && size < kStack) {
        stackLevel[size] = level + 1;
        stackNode[size++] = n.refraction;
      }
      if (n.reflection != kNoIndex && size < kStack) {
        stackLevel[size] = level + 1;
        stackNode[size++] = n.reflection;
      }
    }
    return radiance;
  }

  PN_HOST_DEVICE void operator()(std::uint32_t p) const {
    for (std::uint32_t j = 0; j < wave.samples; ++j) {
      const PathState& path = paths[j * wave.pixels + p];
      if (path.root == kNoIndex) continue;
      if (firstHitWeight) addFirstHit(p, path);
      const Rgb radiance =
          scene.integrator == WfIntegrator::Whitted ? whittedRadiance(path.root) : raycastRadiance(path.root);
      const float lum = luminance(radiance);
      lowLuminance[p] = glm::min(lowLuminance[p], lum);
      highLuminance[p] = glm::max(highLuminance[p], lum);
      if (!isFinite(radiance) || !std::isfinite(path.filterWeight)) {
        ++rejected[p];
        continue;
      }
      weightedSum[p] += DVec3(radiance) * double(path.filterWeight);
      weightSum[p] += double(path.filterWeight);
      if (squaredWeightSum) {
        const double w2 = double(path.filterWeight) * double(path.filterWeight);
        squaredWeightedSquares[p] += w2 * DVec3(radiance) * DVec3(radiance);
        squaredWeightedSum[p] += w2 * DVec3(radiance);
        squaredWeightSum[p] += w2;
      }
    }
  }
};

}  // namespace penumbra::cuda
